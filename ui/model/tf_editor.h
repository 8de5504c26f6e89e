// The transfer-function editor's model: control points added, dragged, removed and
// recoloured with the rules a panel needs (ordered, clamped, never crossing a neighbour, never
// fewer than the TF needs), hit-testing in a panel of a given pixel size, undo, a preset per
// dataset, JSON save/load that keeps the current TF on a bad file, and the histogram's bar
// heights. A revision counter tells the UI when to push the TF into the session.
//
// Owns the edited TransferFunction (raycast/transfer_function.h); no GL, no ImGui. Does not own
// the session: the caller copies transferFunction() into engine::TeachingSession when
// revision() changed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "vvrt/raycast/transfer_function.h"

namespace vvrt::ui {

// The outcome of an operation a user can get wrong (a file, a full editor): ok, or a message
// that names the file and the field.
struct EditorResult {
  bool ok = true;
  std::string message;
  explicit operator bool() const { return ok; }
};

// Where the TF plot sits on screen: density 0..1 left to right over `width` pixels, alpha 0..1
// bottom to top over `height` pixels. (x, y) are pixels from the plot's top-left corner.
struct TfPanel {
  float width = 1.0f;
  float height = 1.0f;
  glm::vec2 toPixels(float density, float alpha) const;  // (density·width, (1 − alpha)·height)
  // The (density, alpha) under a pixel, clamped to [0,1] each.
  glm::vec2 fromPixels(glm::vec2 pixel) const;
};

class TransferFunctionEditor {
 public:
  // The TF needs at least one point (TransferFunction throws on none); the editor keeps the
  // number of points in [kMinPoints, kMaxPoints] so the panel stays usable.
  static constexpr std::size_t kMinPoints = 1;
  static constexpr std::size_t kMaxPoints = 64;
  static constexpr std::size_t kUndoDepth = 100;

  explicit TransferFunctionEditor(TransferFunction tf = TransferFunction::preset("grey"));

  const TransferFunction& transferFunction() const { return tf_; }
  const std::vector<ControlPoint>& points() const { return tf_.points(); }  // sorted by density
  std::size_t size() const { return tf_.points().size(); }
  // Bumped by every change of the TF (edit, undo, preset, load, replace); unchanged by an edit
  // that changes nothing. Compare with the last value pushed to the session.
  std::uint64_t revision() const { return revision_; }

  // Replaces the whole TF (e.g. the session's after a scene load). Undoable.
  void setTransferFunction(const TransferFunction& tf);

  // Adds a point at `density` (clamped to [0,1]) whose colour and alpha are the TF's value there,
  // so the function does not change until the point is moved; with `alpha`, that alpha instead
  // (a click in the plot). Inserted after any point at the same density. Returns the new point's
  // index, or −1 when the editor is full (kMaxPoints) or density is not finite.
  int addPoint(float density, std::optional<float> alpha = std::nullopt);
  // Removes point `index`. False (nothing changes) for an index out of range or when only
  // kMinPoints are left.
  bool removePoint(int index);
  // Moves point `index` to (density, alpha): alpha clamped to [0,1], density clamped to [0,1]
  // and to its neighbours' densities (it may reach a neighbour, making a step, but never passes
  // it, so indices stay as they are). The first point moves in [0, next], the last in [prev, 1].
  // Returns false for a bad index; a move that changes nothing returns true and bumps nothing.
  bool movePoint(int index, float density, float alpha);
  bool setColor(int index, glm::vec3 rgb);    // each channel clamped to [0,1]
  bool setAlpha(int index, float alpha);      // clamped to [0,1]
  bool setDensity(int index, float density);  // as movePoint, keeping the alpha

  // A drag is one undo step however many moves it makes: beginDrag(i), dragTo(...) per mouse
  // move, endDrag(). dragTo without beginDrag behaves as movePoint.
  bool beginDrag(int index);
  bool dragTo(float density, float alpha);
  void endDrag();
  int draggedPoint() const { return dragIndex_; }  // −1 when no drag

  // The point nearest to the cursor at (density, alpha) in `panel`, within `tolerancePixels`
  // (Euclidean, in pixels); −1 when none is that close. Ties go to the later point, which is
  // the one drawn on top.
  int pick(float density, float alpha, const TfPanel& panel, float tolerancePixels = 8.0f) const;
  // The same with the cursor in pixels from the plot's top-left corner.
  int pickPixels(glm::vec2 cursor, const TfPanel& panel, float tolerancePixels = 8.0f) const;

  // Undo of the last edit (a drag, an add, a remove, a colour, a preset, a load, ...).
  bool canUndo() const { return !undo_.empty(); }
  bool undo();

  // Presets (TransferFunction::presetNames()). applyPreset returns a message naming the preset
  // and listing the known ones when it does not exist; the TF is kept then.
  EditorResult applyPreset(const std::string& name);
  // The preset of a dataset: from a VolumeSource::source or Volume::name such as
  // "builtin:buckyball" or "data/Engine_256x256x256_uint8.raw". Builtins map by name
  // (buckyball → bucky, marschner-lobb → ml, head-phantom → phantom, sphere and shells →
  // sphere); files by words in the file name (bucky, engine, hazelnut, mni/t1/brain/mri/head →
  // the matching preset); anything else → "grey".
  static std::string presetForDataset(const std::string& source);
  // applyPreset(presetForDataset(source)).
  EditorResult applyPresetForDataset(const std::string& source);

  // JSON {"points": [[d, r, g, b, a], ...]} (TransferFunction's format). save writes atomically
  // (a temporary file renamed over `path`). load keeps the current TF when the file is missing,
  // is not valid JSON, or has a bad field; the message names the file and the field
  // ("tf.json: field 'points[2]' has a value outside [0,1]"). A successful load is undoable.
  EditorResult save(const std::string& path) const;
  EditorResult load(const std::string& path);

 private:
  // Applies new points (sorted, valid) as one undoable edit; returns false when nothing changed.
  bool commit(std::vector<ControlPoint> points, bool pushUndo = true);
  bool validIndex(int index) const { return index >= 0 && std::size_t(index) < size(); }
  // The density interval point `index` may take.
  glm::vec2 densityRange(int index) const;

  TransferFunction tf_;
  std::uint64_t revision_ = 1;
  std::vector<std::vector<ControlPoint>> undo_;
  int dragIndex_ = -1;
};

// The histogram under the TF plot, from Volume::histogram() (256 bins, bin i holds the densities
// in [i/256, (i+1)/256)).
struct HistogramOptions {
  bool logScale = false;  // heights ∝ log(1 + count) instead of count
  // Most volumes are mostly empty space: its bins would dwarf everything else. With
  // hideLowDensities, the bins whose densities lie below lowDensityThreshold are left out: drawn
  // with height 0 and not counted when finding the tallest bin, so the rest fill the panel.
  // (VVRT dropped densities below 0.07 the same way.)
  bool hideLowDensities = true;
  float lowDensityThreshold = 0.07f;
};

struct HistogramView {
  std::vector<float> heights;      // per bin, in [0,1] of the panel height (1 = the tallest shown bin)
  std::vector<bool> hidden;        // per bin: left out by hideLowDensities
  int firstShownBin = 0;           // the first bin not hidden
  std::uint64_t maxCount = 0;      // the tallest shown bin's count
  std::uint64_t hiddenCount = 0;   // voxels in the hidden bins
  std::uint64_t totalCount = 0;    // all voxels
  float binWidth = 1.0f / 256.0f;  // in density
  // Bar heights in pixels for a panel `panelHeight` pixels tall.
  std::vector<float> barHeights(float panelHeight) const;
};

// Bar heights for any number of bins (Volume::histogram() has 256; an empty input gives an empty
// view). Bin i covers densities [i/n, (i+1)/n); it is hidden when its upper edge is at or below
// the threshold.
HistogramView histogramView(const std::vector<std::uint64_t>& bins, const HistogramOptions& options = {});

}  // namespace vvrt::ui
