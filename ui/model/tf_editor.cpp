// The transfer-function editor: point edits with their ordering and clamping rules, undo,
// presets per dataset, JSON files, and the histogram's bar heights.
#include "vvrt/ui/model/tf_editor.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"

namespace vvrt::ui {

namespace {

float clamp01(float v) { return std::clamp(v, 0.0f, 1.0f); }

bool samePoints(const std::vector<ControlPoint>& a, const std::vector<ControlPoint>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].density != b[i].density || a[i].rgba != b[i].rgba) return false;
  }
  return true;
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

glm::vec2 TfPanel::toPixels(float density, float alpha) const { return {density * width, (1.0f - alpha) * height}; }

glm::vec2 TfPanel::fromPixels(glm::vec2 pixel) const {
  const float d = width > 0.0f ? pixel.x / width : 0.0f;
  const float a = height > 0.0f ? 1.0f - pixel.y / height : 0.0f;
  return {clamp01(d), clamp01(a)};
}

TransferFunctionEditor::TransferFunctionEditor(TransferFunction tf) : tf_(std::move(tf)) {
  if (tf_.points().empty()) tf_ = TransferFunction::preset("grey");  // a default-constructed TF has none
}

bool TransferFunctionEditor::commit(std::vector<ControlPoint> points, bool pushUndo) {
  if (samePoints(points, tf_.points())) return false;
  if (pushUndo) {
    undo_.push_back(tf_.points());
    if (undo_.size() > kUndoDepth) undo_.erase(undo_.begin());
  }
  // The points are kept sorted by the edits; the constructor's stable sort keeps equal
  // densities in the order given (which decides a step, RENDERING.md §5).
  tf_ = TransferFunction(std::move(points));
  ++revision_;
  return true;
}

void TransferFunctionEditor::setTransferFunction(const TransferFunction& tf) {
  if (tf.points().empty()) return;
  endDrag();
  commit(tf.points());
}

glm::vec2 TransferFunctionEditor::densityRange(int index) const {
  const auto& p = points();
  const float lo = index > 0 ? p[std::size_t(index) - 1].density : 0.0f;
  const float hi = std::size_t(index) + 1 < p.size() ? p[std::size_t(index) + 1].density : 1.0f;
  return {lo, hi};
}

int TransferFunctionEditor::addPoint(float density, std::optional<float> alpha) {
  if (size() >= kMaxPoints || !std::isfinite(density)) return -1;
  if (alpha && !std::isfinite(*alpha)) return -1;
  endDrag();
  const float d = clamp01(density);
  ControlPoint cp;
  cp.density = d;
  cp.rgba = tf_.evaluate(d);  // the exact function, so adding a point changes nothing
  if (alpha) cp.rgba.w = clamp01(*alpha);
  std::vector<ControlPoint> pts = points();
  // After every point at density ≤ d: at a step the later point holds, and evaluate(d) is that
  // point's value, so the new one continues it.
  const auto it =
      std::upper_bound(pts.begin(), pts.end(), d, [](float v, const ControlPoint& p) { return v < p.density; });
  const int index = int(it - pts.begin());
  pts.insert(it, cp);
  commit(std::move(pts));  // the list grew, so this always commits (even if the function is the same)
  return index;
}

bool TransferFunctionEditor::removePoint(int index) {
  if (!validIndex(index) || size() <= kMinPoints) return false;
  endDrag();
  std::vector<ControlPoint> pts = points();
  pts.erase(pts.begin() + index);
  commit(std::move(pts));
  return true;
}

bool TransferFunctionEditor::movePoint(int index, float density, float alpha) {
  if (!validIndex(index) || !std::isfinite(density) || !std::isfinite(alpha)) return false;
  const glm::vec2 range = densityRange(index);
  std::vector<ControlPoint> pts = points();
  ControlPoint& p = pts[std::size_t(index)];
  p.density = std::clamp(density, range.x, range.y);
  p.rgba.w = clamp01(alpha);
  // During a drag the undo entry was pushed by beginDrag.
  commit(std::move(pts), /*pushUndo=*/dragIndex_ != index);
  return true;
}

bool TransferFunctionEditor::setDensity(int index, float density) {
  if (!validIndex(index)) return false;
  return movePoint(index, density, points()[std::size_t(index)].rgba.w);
}

bool TransferFunctionEditor::setColor(int index, glm::vec3 rgb) {
  if (!validIndex(index) || !std::isfinite(rgb.x) || !std::isfinite(rgb.y) || !std::isfinite(rgb.z)) return false;
  std::vector<ControlPoint> pts = points();
  ControlPoint& p = pts[std::size_t(index)];
  p.rgba = glm::vec4(clamp01(rgb.x), clamp01(rgb.y), clamp01(rgb.z), p.rgba.w);
  commit(std::move(pts));
  return true;
}

bool TransferFunctionEditor::setAlpha(int index, float alpha) {
  if (!validIndex(index) || !std::isfinite(alpha)) return false;
  std::vector<ControlPoint> pts = points();
  pts[std::size_t(index)].rgba.w = clamp01(alpha);
  commit(std::move(pts));
  return true;
}

bool TransferFunctionEditor::beginDrag(int index) {
  if (!validIndex(index)) return false;
  dragIndex_ = index;
  // One undo entry for the whole drag; dropped again in endDrag() when nothing moved.
  undo_.push_back(points());
  if (undo_.size() > kUndoDepth) undo_.erase(undo_.begin());
  return true;
}

bool TransferFunctionEditor::dragTo(float density, float alpha) {
  if (dragIndex_ < 0) return false;
  return movePoint(dragIndex_, density, alpha);
}

void TransferFunctionEditor::endDrag() {
  if (dragIndex_ < 0) return;
  dragIndex_ = -1;
  if (!undo_.empty() && samePoints(undo_.back(), points())) undo_.pop_back();
}

int TransferFunctionEditor::pick(float density, float alpha, const TfPanel& panel, float tolerancePixels) const {
  return pickPixels(panel.toPixels(density, alpha), panel, tolerancePixels);
}

int TransferFunctionEditor::pickPixels(glm::vec2 cursor, const TfPanel& panel, float tolerancePixels) const {
  int best = -1;
  float bestDistance = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < size(); ++i) {
    const ControlPoint& p = points()[i];
    const float dist = glm::length(panel.toPixels(p.density, p.rgba.w) - cursor);
    if (dist <= tolerancePixels && dist <= bestDistance) {
      best = int(i);
      bestDistance = dist;
    }
  }
  return best;
}

bool TransferFunctionEditor::undo() {
  if (undo_.empty()) return false;
  dragIndex_ = -1;
  std::vector<ControlPoint> previous = std::move(undo_.back());
  undo_.pop_back();
  tf_ = TransferFunction(std::move(previous));
  ++revision_;
  return true;
}

EditorResult TransferFunctionEditor::applyPreset(const std::string& name) {
  try {
    const TransferFunction preset = TransferFunction::preset(name);
    endDrag();
    commit(preset.points());
    return {};
  } catch (const InputError& e) {
    return {false, e.what()};
  }
}

std::string TransferFunctionEditor::presetForDataset(const std::string& source) {
  const std::string s = lower(source);
  const std::string builtin = "builtin:";
  if (s.rfind(builtin, 0) == 0) {
    const std::string name = s.substr(builtin.size());
    if (name == "buckyball") return "bucky";
    if (name == "marschner-lobb") return "ml";
    if (name == "head-phantom") return "phantom";
    if (name == "sphere" || name == "shells") return "sphere";
    return "grey";
  }
  // A file: words in its name (the folder does not count).
  const std::string file = std::filesystem::path(s).filename().string();
  const auto has = [&](const char* word) { return file.find(word) != std::string::npos; };
  if (has("bucky")) return "bucky";
  if (has("engine")) return "engine";
  if (has("hazelnut")) return "hazelnut";
  if (has("mni") || has("t1") || has("brain") || has("mri") || has("head")) return "mri";
  return "grey";
}

EditorResult TransferFunctionEditor::applyPresetForDataset(const std::string& source) {
  return applyPreset(presetForDataset(source));
}

EditorResult TransferFunctionEditor::save(const std::string& path) const {
  try {
    writeFileAtomic(path, tf_.toJson() + "\n");
    return {};
  } catch (const InputError& e) {
    return {false, e.what()};
  }
}

EditorResult TransferFunctionEditor::load(const std::string& path) {
  try {
    if (!std::filesystem::exists(path)) return {false, path + ": no such transfer-function file"};
    TransferFunction loaded = TransferFunction::fromFile(path);
    if (loaded.points().size() > kMaxPoints) {
      return {false, path + ": field 'points' has " + std::to_string(loaded.points().size()) +
                         " points; the editor takes at most " + std::to_string(kMaxPoints)};
    }
    endDrag();
    commit(loaded.points());
    return {};
  } catch (const InputError& e) {
    // TransferFunction's messages start with the file and name the field.
    return {false, e.what()};
  }
}

std::vector<float> HistogramView::barHeights(float panelHeight) const {
  std::vector<float> out(heights.size());
  for (std::size_t i = 0; i < heights.size(); ++i) out[i] = heights[i] * panelHeight;
  return out;
}

HistogramView histogramView(const std::vector<std::uint64_t>& bins, const HistogramOptions& options) {
  HistogramView v;
  const std::size_t n = bins.size();
  v.heights.assign(n, 0.0f);
  v.hidden.assign(n, false);
  if (n == 0) return v;
  v.binWidth = 1.0f / float(n);
  v.firstShownBin = int(n);
  for (std::size_t i = 0; i < n; ++i) {
    v.totalCount += bins[i];
    const float upper = float(i + 1) / float(n);
    const bool hide = options.hideLowDensities && upper <= options.lowDensityThreshold;
    v.hidden[i] = hide;
    if (hide) {
      v.hiddenCount += bins[i];
      continue;
    }
    if (v.firstShownBin == int(n)) v.firstShownBin = int(i);
    v.maxCount = std::max(v.maxCount, bins[i]);
  }
  if (v.maxCount == 0) return v;
  const double top = options.logScale ? std::log1p(double(v.maxCount)) : double(v.maxCount);
  for (std::size_t i = 0; i < n; ++i) {
    if (v.hidden[i]) continue;
    const double h = options.logScale ? std::log1p(double(bins[i])) : double(bins[i]);
    v.heights[i] = float(h / top);
  }
  return v;
}

}  // namespace vvrt::ui
