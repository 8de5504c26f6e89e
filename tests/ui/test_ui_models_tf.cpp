// ctest-labels: ui unit
// The transfer-function editor model (ui/model/tf_editor.h): edits keep the points ordered and
// clamped and never cross a neighbour, adding a point leaves the function as it was, removing
// stops at the minimum, hit-testing in pixels, undo, presets per dataset, JSON save → load
// round trip, bad files keep the TF and name the file and field, and the histogram's heights.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/tests/support/test_volumes.h"
#include "vvrt/ui/model/tf_editor.h"

namespace vvrt {
namespace {

using ui::TransferFunctionEditor;

void expectOrdered(const TransferFunctionEditor& e) {
  for (std::size_t i = 0; i < e.size(); ++i) {
    const ControlPoint& p = e.points()[i];
    EXPECT_GE(p.density, 0.0f);
    EXPECT_LE(p.density, 1.0f);
    for (int c = 0; c < 4; ++c) {
      EXPECT_GE(p.rgba[c], 0.0f);
      EXPECT_LE(p.rgba[c], 1.0f);
    }
    if (i > 0) {
      EXPECT_LE(e.points()[i - 1].density, p.density) << "points out of order at " << i;
    }
  }
}

bool samePoints(const std::vector<ControlPoint>& a, const std::vector<ControlPoint>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].density != b[i].density || a[i].rgba != b[i].rgba) return false;
  return true;
}

TEST(TfEditor, AddingAPointKeepsTheFunction) {
  TransferFunctionEditor e(TransferFunction::preset("engine"));
  const TransferFunction before = e.transferFunction();
  const auto rev = e.revision();
  const int i = e.addPoint(0.4f);
  ASSERT_GE(i, 0);
  EXPECT_EQ(e.size(), before.points().size() + 1);
  EXPECT_EQ(e.points()[std::size_t(i)].density, 0.4f);
  EXPECT_GT(e.revision(), rev);
  expectOrdered(e);
  for (int k = 0; k <= 200; ++k) {
    const float d = float(k) / 200.0f;
    const glm::vec4 a = before.evaluate(d), b = e.transferFunction().evaluate(d);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[c], b[c], 1e-6f) << "d = " << d;
  }
  // A click in the plot sets the alpha; out-of-range densities are clamped; NaN is refused.
  const int j = e.addPoint(1.7f, 0.25f);
  ASSERT_GE(j, 0);
  EXPECT_EQ(e.points()[std::size_t(j)].density, 1.0f);
  EXPECT_EQ(e.points()[std::size_t(j)].rgba.w, 0.25f);
  EXPECT_EQ(e.addPoint(std::nanf("")), -1);
  expectOrdered(e);
}

TEST(TfEditor, AddingStopsAtTheMaximum) {
  TransferFunctionEditor e;
  while (e.size() < TransferFunctionEditor::kMaxPoints) ASSERT_GE(e.addPoint(0.5f), 0);
  EXPECT_EQ(e.addPoint(0.5f), -1);
  EXPECT_EQ(e.size(), TransferFunctionEditor::kMaxPoints);
}

TEST(TfEditor, MovesAreClampedAndNeverCrossANeighbour) {
  TransferFunctionEditor e(TransferFunction::preset("bucky"));  // 0.2, 0.4, 0.7, 0.9, 1.0
  ASSERT_EQ(e.size(), 5u);
  // Past the right neighbour: stops on it (a step), keeps its index.
  EXPECT_TRUE(e.movePoint(1, 0.95f, 0.5f));
  EXPECT_EQ(e.points()[1].density, 0.7f);
  EXPECT_EQ(e.points()[1].rgba.w, 0.5f);
  expectOrdered(e);
  // Past the left neighbour.
  EXPECT_TRUE(e.movePoint(2, 0.1f, 0.3f));
  EXPECT_EQ(e.points()[2].density, 0.7f);  // the left neighbour now sits at 0.7
  // Alpha clamped to [0,1].
  EXPECT_TRUE(e.movePoint(3, 0.8f, 1.5f));
  EXPECT_EQ(e.points()[3].rgba.w, 1.0f);
  EXPECT_TRUE(e.movePoint(3, 0.8f, -2.0f));
  EXPECT_EQ(e.points()[3].rgba.w, 0.0f);
  // Endpoints: the first moves down to 0, the last up to 1, never beyond.
  EXPECT_TRUE(e.movePoint(0, -0.5f, 0.0f));
  EXPECT_EQ(e.points()[0].density, 0.0f);
  EXPECT_TRUE(e.movePoint(4, 0.5f, 0.3f));
  EXPECT_EQ(e.points()[4].density, 0.8f);  // stopped by point 3 at 0.8
  EXPECT_TRUE(e.movePoint(4, 3.0f, 0.3f));
  EXPECT_EQ(e.points()[4].density, 1.0f);
  expectOrdered(e);
  // Bad input changes nothing.
  const auto rev = e.revision();
  EXPECT_FALSE(e.movePoint(5, 0.5f, 0.5f));
  EXPECT_FALSE(e.movePoint(-1, 0.5f, 0.5f));
  EXPECT_FALSE(e.movePoint(2, std::nanf(""), 0.5f));
  EXPECT_TRUE(e.movePoint(2, e.points()[2].density, e.points()[2].rgba.w));  // no change, no revision
  EXPECT_EQ(e.revision(), rev);
}

TEST(TfEditor, ColourAndAlphaPerPoint) {
  TransferFunctionEditor e(TransferFunction::preset("grey"));
  EXPECT_TRUE(e.setColor(1, glm::vec3(1.5f, 0.25f, -1.0f)));
  EXPECT_EQ(glm::vec3(e.points()[1].rgba), glm::vec3(1.0f, 0.25f, 0.0f));
  EXPECT_EQ(e.points()[1].rgba.w, 1.0f);  // alpha kept
  EXPECT_TRUE(e.setAlpha(0, 0.4f));
  EXPECT_EQ(e.points()[0].rgba.w, 0.4f);
  EXPECT_TRUE(e.setDensity(0, 0.3f));
  EXPECT_EQ(e.points()[0].density, 0.3f);
  EXPECT_FALSE(e.setColor(2, glm::vec3(1)));
  EXPECT_FALSE(e.setAlpha(2, 0.5f));
}

TEST(TfEditor, RemovingStopsAtTheMinimum) {
  TransferFunctionEditor e(TransferFunction::preset("engine"));
  while (e.size() > TransferFunctionEditor::kMinPoints) ASSERT_TRUE(e.removePoint(0));
  EXPECT_FALSE(e.removePoint(0));
  EXPECT_EQ(e.size(), TransferFunctionEditor::kMinPoints);
  EXPECT_FALSE(e.removePoint(7));
}

TEST(TfEditor, PickFindsTheNearestPointWithinTheTolerance) {
  TransferFunctionEditor e(TransferFunction::preset("bucky"));
  const ui::TfPanel panel{400.0f, 100.0f};
  // Point 2 is (0.7, 0.3): pixel (280, 70).
  EXPECT_EQ(panel.toPixels(0.7f, 0.3f), glm::vec2(280.0f, 70.0f));
  EXPECT_EQ(e.pickPixels({283.0f, 66.0f}, panel, 8.0f), 2);
  EXPECT_EQ(e.pick(0.705f, 0.31f, panel, 8.0f), 2);
  EXPECT_EQ(e.pickPixels({300.0f, 70.0f}, panel, 8.0f), -1);  // 20 px away
  EXPECT_EQ(e.pickPixels({300.0f, 70.0f}, panel, 25.0f), 2);
  // (0.9, 0.3) and (1.0, 0.3) are 40 px apart: the nearer one wins.
  EXPECT_EQ(e.pickPixels({395.0f, 70.0f}, panel, 30.0f), 4);
  EXPECT_EQ(e.pickPixels({365.0f, 70.0f}, panel, 30.0f), 3);
  const glm::vec2 da = panel.fromPixels({100.0f, 25.0f});
  EXPECT_FLOAT_EQ(da.x, 0.25f);
  EXPECT_FLOAT_EQ(da.y, 0.75f);
  EXPECT_EQ(panel.fromPixels({-10.0f, 500.0f}), glm::vec2(0.0f, 0.0f));
}

TEST(TfEditor, UndoRestoresTheLastEditAndADragIsOneEdit) {
  TransferFunctionEditor e(TransferFunction::preset("bucky"));
  const auto original = e.points();
  EXPECT_FALSE(e.canUndo());
  ASSERT_TRUE(e.beginDrag(2));
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(e.dragTo(0.7f + 0.01f * float(i), 0.3f + 0.05f * float(i)));
  e.endDrag();
  EXPECT_EQ(e.draggedPoint(), -1);
  EXPECT_FALSE(samePoints(e.points(), original));
  const auto afterDrag = e.points();
  ASSERT_TRUE(e.setColor(0, glm::vec3(1, 0, 0)));
  ASSERT_TRUE(e.undo());
  EXPECT_TRUE(samePoints(e.points(), afterDrag));
  const auto rev = e.revision();
  ASSERT_TRUE(e.undo());  // the whole drag at once
  EXPECT_TRUE(samePoints(e.points(), original));
  EXPECT_GT(e.revision(), rev);
  EXPECT_FALSE(e.canUndo());
  EXPECT_FALSE(e.undo());
  // A drag that moves nothing leaves no undo entry.
  ASSERT_TRUE(e.beginDrag(1));
  e.endDrag();
  EXPECT_FALSE(e.canUndo());
}

TEST(TfEditor, PresetPerDataset) {
  EXPECT_EQ(TransferFunctionEditor::presetForDataset("builtin:buckyball"), "bucky");
  EXPECT_EQ(TransferFunctionEditor::presetForDataset("builtin:marschner-lobb"), "ml");
  EXPECT_EQ(TransferFunctionEditor::presetForDataset("builtin:head-phantom"), "phantom");
  EXPECT_EQ(TransferFunctionEditor::presetForDataset("builtin:sphere"), "sphere");
  EXPECT_EQ(TransferFunctionEditor::presetForDataset("data/Engine_256x256x256_uint8.raw"), "engine");
  EXPECT_EQ(TransferFunctionEditor::presetForDataset("/x/hazelnut.nrrd"), "hazelnut");
  EXPECT_EQ(TransferFunctionEditor::presetForDataset("bucky.raw"), "bucky");
  EXPECT_EQ(TransferFunctionEditor::presetForDataset("../volumes/mni152_t1_197x233x189_uint8.nii.gz"), "mri");
  EXPECT_EQ(TransferFunctionEditor::presetForDataset("engine-dir/other.raw"), "grey");  // the folder does not count
  // Every mapped preset exists.
  for (const char* s : {"builtin:buckyball", "builtin:marschner-lobb", "builtin:head-phantom", "builtin:shells",
                        "engine.raw", "hazelnut.raw", "mni.nii", "x.raw"}) {
    TransferFunctionEditor e;
    EXPECT_TRUE(e.applyPresetForDataset(s)) << s;
  }
  TransferFunctionEditor e;
  ASSERT_TRUE(e.applyPresetForDataset("builtin:buckyball"));
  EXPECT_TRUE(samePoints(e.points(), TransferFunction::preset("bucky").points()));
  const auto rev = e.revision();
  const ui::EditorResult bad = e.applyPreset("nope");
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.message.find("nope"), std::string::npos) << bad.message;
  EXPECT_EQ(e.revision(), rev);
}

TEST(TfEditor, SaveLoadRoundTrip) {
  test::ScratchDir dir;
  TransferFunctionEditor e(TransferFunction::preset("hazelnut"));
  e.addPoint(0.123456f, 0.654321f);
  e.setColor(2, glm::vec3(0.1f, 0.2f, 0.3f));
  const std::string path = dir.file("tf.json");
  ASSERT_TRUE(e.save(path)) << e.save(path).message;
  TransferFunctionEditor loaded;
  const auto rev = loaded.revision();
  const ui::EditorResult r = loaded.load(path);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(samePoints(loaded.points(), e.points()));
  EXPECT_GT(loaded.revision(), rev);
  // The file is what TransferFunction reads, too.
  EXPECT_TRUE(samePoints(TransferFunction::fromFile(path).points(), e.points()));
  // And a load is undoable.
  ASSERT_TRUE(loaded.undo());
  EXPECT_TRUE(samePoints(loaded.points(), TransferFunction::preset("grey").points()));
}

TEST(TfEditor, ABadFileKeepsTheTransferFunctionAndNamesFileAndField) {
  test::ScratchDir dir;
  TransferFunctionEditor e(TransferFunction::preset("engine"));
  const auto before = e.points();
  const auto rev = e.revision();
  struct Bad {
    std::string name, text, mustMention;
  };
  const Bad cases[] = {
      {"range.json", R"({"points": [[0, 0, 0, 0, 0], [0.5, 1, 1.5, 1, 1]]})", "points[1]"},
      {"short.json", R"({"points": [[0, 0, 0, 0, 0], [0.5, 1, 1]]})", "points[1]"},
      {"unknown.json", R"({"pointz": []})", "pointz"},
      {"empty.json", R"({"points": []})", "points"},
      {"broken.json", R"({"points": [[0, 0, 0, 0)", "not valid JSON"},
  };
  for (const Bad& b : cases) {
    const std::string path = dir.file(b.name);
    writeFileAtomic(path, b.text);
    const ui::EditorResult r = e.load(path);
    EXPECT_FALSE(r.ok) << b.name;
    EXPECT_NE(r.message.find(path), std::string::npos) << r.message;
    EXPECT_NE(r.message.find(b.mustMention), std::string::npos) << r.message;
    EXPECT_TRUE(samePoints(e.points(), before)) << b.name;
    EXPECT_EQ(e.revision(), rev) << b.name;
  }
  const ui::EditorResult missing = e.load(dir.file("missing.json"));
  EXPECT_FALSE(missing.ok);
  EXPECT_NE(missing.message.find("missing.json"), std::string::npos);
  const ui::EditorResult unwritable = e.save(dir.file("no/such/folder/tf.json"));
  EXPECT_FALSE(unwritable.ok);
  EXPECT_NE(unwritable.message.find("tf.json"), std::string::npos) << unwritable.message;
  EXPECT_TRUE(samePoints(e.points(), before));
}

TEST(TfHistogram, HidesTheEmptyLowDensitiesAndScalesToTheRest) {
  std::vector<std::uint64_t> bins(256, 0);
  bins[0] = 1000000;  // empty space
  bins[5] = 5000;
  bins[100] = 100;
  bins[200] = 400;
  const ui::HistogramView shown = ui::histogramView(bins);  // defaults: hide below 0.07, linear
  EXPECT_TRUE(shown.hidden[0]);
  EXPECT_TRUE(shown.hidden[5]);
  EXPECT_FALSE(shown.hidden[100]);
  EXPECT_EQ(shown.heights[0], 0.0f);
  EXPECT_EQ(shown.heights[5], 0.0f);
  EXPECT_EQ(shown.maxCount, 400u);
  EXPECT_FLOAT_EQ(shown.heights[200], 1.0f);
  EXPECT_FLOAT_EQ(shown.heights[100], 0.25f);
  EXPECT_EQ(shown.hiddenCount, 1005000u);
  EXPECT_EQ(shown.totalCount, 1005500u);
  // Bin 17 reaches above 0.07 (18/256 = 0.0703): the first shown.
  EXPECT_EQ(shown.firstShownBin, 17);
  const std::vector<float> px = shown.barHeights(80.0f);
  EXPECT_FLOAT_EQ(px[100], 20.0f);

  ui::HistogramOptions all;
  all.hideLowDensities = false;
  const ui::HistogramView full = ui::histogramView(bins, all);
  EXPECT_FLOAT_EQ(full.heights[0], 1.0f);
  EXPECT_LT(full.heights[200], 0.001f);

  ui::HistogramOptions logScale;
  logScale.logScale = true;
  const ui::HistogramView lg = ui::histogramView(bins, logScale);
  EXPECT_FLOAT_EQ(lg.heights[200], 1.0f);
  EXPECT_NEAR(lg.heights[100], std::log1p(100.0) / std::log1p(400.0), 1e-6);
  EXPECT_GT(lg.heights[100], shown.heights[100]);  // the log scale lifts the small bars

  EXPECT_TRUE(ui::histogramView({}).heights.empty());
}

TEST(TfHistogram, FromAVolumesHistogram) {
  const Volume v = makeBuiltinVolume("shells", glm::ivec3(32));
  const ui::HistogramView view = ui::histogramView(v.histogram());
  ASSERT_EQ(view.heights.size(), 256u);
  EXPECT_EQ(view.totalCount, v.voxelCount());
  float tallest = 0;
  for (float h : view.heights) {
    EXPECT_GE(h, 0.0f);
    EXPECT_LE(h, 1.0f);
    tallest = std::max(tallest, h);
  }
  EXPECT_EQ(tallest, 1.0f);
  // Every shown bin is its count over the tallest shown count; hidden ones are 0.
  for (std::size_t i = 0; i < 256; ++i) {
    if (view.hidden[i]) EXPECT_EQ(view.heights[i], 0.0f) << i;
    else EXPECT_FLOAT_EQ(view.heights[i], float(double(v.histogram()[i]) / double(view.maxCount))) << i;
  }
  EXPECT_GT(view.hiddenCount, 0u);
}

}  // namespace
}  // namespace vvrt
