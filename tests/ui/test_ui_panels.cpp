// ctest-labels: ui gl
// The panels, headless (OSMesa + ImGui fed by scripted input): a PNG of each panel; clicks and
// drags through ImGui's IO change the settings model, the tracer's records and the rendered
// image; the ray calculation panel shows what `vvrt trace` writes for the pixel; a tutorial step
// completes when its action is done and not before; a bad file keeps the volume with a message;
// the headset's quad takes a synthetic pointer ray.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/dicom_writer.h"
#include "vvrt/tests/support/gltf_files.h"
#include "vvrt/tests/support/gltf_validator.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/test_output.h"
#include "vvrt/tests/ui/headless_panels.h"
#include "vvrt/ui/headless_ui.h"
#include "vvrt/ui/scene_picking.h"
#include "vvrt/ui/teaching_ui.h"
#include "vvrt/ui/world_panel.h"

namespace vvrt::ui {
namespace {

namespace fs = std::filesystem;

fs::path outputDir() { return test::outputDir("ui"); }

using fixtures::sphereScene;

std::size_t differingBytes(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) n += a[i] != b[i] ? 1u : 0u;
  return n;
}

// A cubic NRRD of `n`³ uint8 voxels: a ball of density 200 in a field of 20.
void writeBallNrrd(const fs::path& path, int n) {
  std::ofstream out(path, std::ios::binary);
  out << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: " << n << " " << n << " " << n << "\nencoding: raw\n\n";
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const glm::vec3 d = (glm::vec3(x, y, z) + 0.5f) / float(n) - 0.5f;
        out.put(char(glm::length(d) < 0.35f ? 200 : 20));
      }
}

std::size_t distinctColours(const std::vector<std::uint8_t>& rgb) {
  std::set<std::uint32_t> seen;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3)
    seen.insert(std::uint32_t(rgb[i]) << 16 | std::uint32_t(rgb[i + 1]) << 8 | rgb[i + 2]);
  return seen.size();
}

class UiPanels : public fixtures::HeadlessPanels {
 protected:
  void SetUp() override { start({1000, 760}); }
  void idle(int frames = 2, std::optional<Panel> single = std::nullopt) { HeadlessPanels::idle(frames, single); }

  std::vector<std::uint8_t> sceneImage() {
    ScriptedInput in;
    headless_->frame(*ui_, *frame_, in, std::nullopt, true);
    return headless_->readRgb8();
  }
  std::vector<std::uint8_t> sceneImageFrom(const Camera& observer) {
    ScriptedInput in;
    headless_->frame(*ui_, *frame_, in, std::nullopt, true, &observer);
    return headless_->readRgb8();
  }
  // Types `text` into the text field under `key` (of the single panel `panel`), optionally
  // pressing Enter after it.
  void type(const std::string& key, const std::string& text, Panel panel, bool enter = false) {
    const glm::vec2 field = at(key);
    headless_->click(*ui_, *frame_, field, panel);
    ScriptedInput in;
    in.mouse = field;
    in.text = text;
    headless_->frame(*ui_, *frame_, in, panel);
    in.text.clear();
    in.enter = enter;  // the last frame: what Enter started is still running or not yet taken
    headless_->frame(*ui_, *frame_, in, panel);
  }
};

TEST_F(UiPanels, EveryPanelRendersToAPng) {
  live_->sceneOptions.selectedPixel = glm::ivec2(1, 1);
  for (Panel p : allPanels()) {
    idle(3, p);
    const fs::path out = outputDir() / ("panel_" + std::to_string(int(p)) + ".png");
    headless_->savePng(out.string());
    const std::vector<std::uint8_t> rgb = headless_->readRgb8();
    // A panel with text and widgets has many colours (antialiased glyphs), a blank frame one.
    EXPECT_GT(distinctColours(rgb), 20u) << toString(p) << " looks empty: " << out;
  }
  // The whole layout over the live scene.
  sceneImage();
  headless_->savePng((outputDir() / "all_panels.png").string());
}

TEST_F(UiPanels, ClickingACompositingMethodChangesSettingsRecordsAndImage) {
  const std::vector<std::uint8_t> before = sceneImage();
  const std::uint64_t traces = live_->session.traceCount();
  const glm::vec3 pixelBefore = live_->session.records()[4].pixel;
  ASSERT_EQ(live_->session.scene().render.compositing, Compositing::Accumulate);
  headless_->click(*ui_, *frame_, at("Controls/Compositing/Maximum"));
  EXPECT_EQ(live_->session.scene().render.compositing, Compositing::Maximum);
  const glm::vec3 pixelAfter = live_->session.records()[4].pixel;
  EXPECT_GT(live_->session.traceCount(), traces);
  EXPECT_NE(pixelBefore, pixelAfter);
  const std::vector<std::uint8_t> after = sceneImage();
  EXPECT_GT(differingBytes(before, after), 1000u);
  headless_->savePng((outputDir() / "maximum.png").string());
}

// The clip plane checkbox (RENDERING.md §9): on, it keeps z <= 0 (normal +z, offset 0), so the
// virtual camera's centre ray (from z = 2.2 towards the origin) is marched from z = 0 on; the
// records, the ray calculation's end and the scene image follow. Off again: back as it was.
TEST_F(UiPanels, TheClipPlaneCheckboxCutsTheRecordsAndTheImage) {
  const std::vector<std::uint8_t> before = sceneImage();
  ASSERT_TRUE(live_->session.scene().render.clipPlanes.empty());
  const RayRecord unclipped = live_->session.records()[4];
  ASSERT_TRUE(unclipped.hitBox);
  ASSERT_FALSE(unclipped.clipped);
  headless_->click(*ui_, *frame_, at("Controls/Clip plane"));
  ASSERT_EQ(live_->session.scene().render.clipPlanes.size(), 1u);
  const RayRecord clipped = live_->session.records()[4];
  EXPECT_TRUE(clipped.clipped);
  const glm::vec3 eye = live_->session.scene().virtualScreen.camera.eye;
  EXPECT_NEAR(clipped.entry.z, 0.0f, 1e-4f)
      << "the centre ray should enter the kept half at z = 0 (eye " << eye.z << ")";
  EXPECT_GT(clipped.t0, unclipped.t0);
  ASSERT_TRUE(ui_->item("Controls/Clip plane offset")) << "the plane's sliders appear once it is on";
  const std::vector<std::uint8_t> after = sceneImage();
  EXPECT_GT(differingBytes(before, after), 1000u);
  headless_->savePng((outputDir() / "clip_plane.png").string());
  headless_->click(*ui_, *frame_, at("Controls/Clip plane"));
  EXPECT_TRUE(live_->session.scene().render.clipPlanes.empty());
  EXPECT_FALSE(live_->session.records()[4].clipped);
}

TEST_F(UiPanels, DraggingATransferFunctionPointChangesTheTfAndTheRecords) {
  ASSERT_TRUE(ui_->item("TF/plot"));
  const ItemRect plot = *ui_->item("TF/plot");
  const std::vector<ControlPoint> points = live_->session.scene().transferFunction.points();
  // The point with the highest alpha that is not at an end, dragged down to alpha 0.
  int index = -1;
  for (int i = 0; i < int(points.size()); ++i) {
    if (points[std::size_t(i)].rgba.w > 0.05f &&
        (index < 0 || points[std::size_t(i)].rgba.w > points[std::size_t(index)].rgba.w))
      index = i;
  }
  ASSERT_GE(index, 0);
  const glm::vec2 size = plot.max - plot.min;
  const ControlPoint& p = points[std::size_t(index)];
  // Inside the plot by a pixel or two (a point at density 1 sits on its right edge; picking has a
  // tolerance of several pixels).
  const glm::vec2 from = glm::clamp(plot.min + glm::vec2(p.density * size.x, (1.0f - p.rgba.w) * size.y),
                                    plot.min + 2.0f, plot.max - 2.0f);
  // Past the plot's bottom edge, as a hand does: the editor clamps the alpha to 0.
  const glm::vec2 to(from.x, plot.max.y + 10.0f);
  const glm::vec3 pixelBefore = live_->session.records()[4].pixel;
  const std::uint64_t tfRevision = live_->session.tfRevision();
  headless_->drag(*ui_, *frame_, from, to);
  EXPECT_GT(live_->session.tfRevision(), tfRevision);
  EXPECT_LT(live_->session.scene().transferFunction.points()[std::size_t(index)].rgba.w, 0.02f);
  EXPECT_NE(live_->session.records()[4].pixel, pixelBefore);
  headless_->savePng((outputDir() / "tf_dragged.png").string());
}

TEST_F(UiPanels, ClickingAPreviewPixelSelectsItsRayAndShowsItsCalculation) {
  headless_->click(*ui_, *frame_, at("Preview/pixel 2,1"));
  ASSERT_TRUE(live_->sceneOptions.selectedPixel.has_value());
  EXPECT_EQ(*live_->sceneOptions.selectedPixel, glm::ivec2(2, 1));
  idle();
  ASSERT_NE(ui_->shownCalculation(), nullptr);
  EXPECT_EQ(ui_->shownCalculation()->pixel, glm::ivec2(2, 1));
  // The table opens on the first sample that matters (the empty ones before it folded).
  const int first = ui_->shownCalculation()->leadingEmptyRows;
  const std::string firstRow = "Ray/row " + std::to_string(first);
  EXPECT_TRUE(ui_->item(firstRow).has_value());
  // Only that ray is drawn: its cylinders are the only ones (plus the camera's lens).
  live_->prepare(headless_->renderer());
  EXPECT_LE(live_->geometry().cylinders.size(), 4u);
  // A row selected in the table highlights its sample in the scene (a magenta sphere) with its 8 voxels.
  headless_->click(*ui_, *frame_, at(firstRow));
  EXPECT_EQ(ui_->selectedRow(), first);
  idle();
  // The magenta sphere and its 8 voxels, beside the voxel grid's centres along the ray.
  EXPECT_GT(ui_->voxelGridCells(), 0);
  EXPECT_GE(live_->extraGeometry.spheres.size(), 9u + 8u);
  EXPECT_TRUE(ui_->item("Ray/trilinear").has_value());
  headless_->savePng((outputDir() / "ray_selected.png").string());
  sceneImage();
  headless_->savePng((outputDir() / "ray_selected_scene.png").string());
}

TEST_F(UiPanels, ASelectedRowIsHighlightedVisiblyInTheSceneView) {
  // The centre pixel's ray runs through the sphere; a sample inside it is selected in the table.
  headless_->click(*ui_, *frame_, at("Preview/pixel 1,1"));
  idle();
  const RayCalculation* calc = ui_->shownCalculation();
  ASSERT_NE(calc, nullptr);
  ASSERT_GE(calc->rows.size(), 3u);
  // The first row the table shows whole that is at the sphere's surface (density ≥ 0.5): the
  // observer beside the ray sees it; deeper ones are hidden behind the opaque sphere.
  int row = -1;
  const ItemRect table = ui_->item("Ray/table").value_or(ItemRect{});
  for (int r = 0; r < int(calc->rows.size()) && row < 0; ++r) {
    const std::optional<ItemRect> item = ui_->item("Ray/row " + std::to_string(r));
    if (item && item->max.y <= table.max.y - 12.0f && calc->rows[std::size_t(r)].density >= 0.5f) row = r;
  }
  ASSERT_GE(row, 1);
  const glm::vec3 sample = calc->rows[std::size_t(row)].position;
  const glm::vec3 dir = live_->session.records()[4].direction;
  // An observer beside the ray, looking at that sample: it projects to the image's centre.
  const glm::vec3 side = glm::normalize(glm::cross(dir, glm::vec3(0, 1, 0)));
  const Camera observer{sample + 0.9f * side + glm::vec3(0, 0.3f, 0), sample, glm::vec3(0, 1, 0), 40.0f};
  const std::vector<std::uint8_t> plain = sceneImageFrom(observer);
  headless_->savePng((outputDir() / "highlight_off.png").string());
  headless_->click(*ui_, *frame_, at("Ray/row " + std::to_string(row)));
  ASSERT_EQ(ui_->selectedRow(), row);
  const std::vector<std::uint8_t> lit = sceneImageFrom(observer);
  headless_->savePng((outputDir() / "highlight_on.png").string());
  // Near the centre, the highlight (a magenta sphere, its 8 voxels, the cell's edges) changes many
  // pixels and adds bright ones; far from it nothing changes.
  const glm::ivec2 size = headless_->size();
  std::size_t changedNear = 0, brightNear = 0, brightBefore = 0, changedFar = 0;
  for (int y = 0; y < size.y; ++y) {
    for (int x = 0; x < size.x; ++x) {
      const std::size_t i = (std::size_t(y) * std::size_t(size.x) + std::size_t(x)) * 3;
      const bool changed = plain[i] != lit[i] || plain[i + 1] != lit[i + 1] || plain[i + 2] != lit[i + 2];
      const float r = glm::length(glm::vec2(x, y) - glm::vec2(size) * 0.5f);
      // Magenta: strong red and blue, weak green (nothing else in this scene is).
      auto bright = [&](const std::vector<std::uint8_t>& img) {
        return img[i] > 150 && img[i + 2] > 110 && int(img[i + 1]) < std::min(int(img[i]), int(img[i + 2])) - 60;
      };
      if (r < 60.0f) {
        changedNear += changed ? 1u : 0u;
        brightNear += bright(lit) ? 1u : 0u;
        brightBefore += bright(plain) ? 1u : 0u;
      } else if (r > 0.45f * float(size.y) && x > 300 && x < size.x - 400 && y < size.y - 300) {
        changedFar += changed ? 1u : 0u;  // the 3D view's part away from the panels
      }
    }
  }
  EXPECT_GT(changedNear, 400u) << "the highlight barely shows: " << outputDir() / "highlight_on.png";
  EXPECT_GT(brightNear, brightBefore + 100u) << "no magenta sphere at the sample";
  EXPECT_LT(changedFar, 50u);
}

TEST_F(UiPanels, ClickingARayInThe3DViewSelectsIt) {
  const Scene& scene = live_->session.scene();
  const RayRecord& ray = live_->session.records()[5];  // pixel (2, 1)
  ASSERT_TRUE(ray.hitBox);
  // A pick ray from the side through the middle of that ray inside the volume.
  const glm::vec3 middle = ray.origin + 0.5f * (ray.t0 + ray.t1) * ray.direction;
  const glm::vec3 side = glm::normalize(glm::cross(ray.direction, glm::vec3(0, 1, 0)));
  PickRay pick{middle + 2.0f * side, -side};
  live_->sceneOptions.showScreen = true;
  const engine::ScenePick hit = live_->pick(pick.origin, pick.direction);
  // The ray or one of its samples (LiveScene::pick: one Embree query), either way pixel (2, 1).
  EXPECT_TRUE(hit.kind == engine::PickKind::Ray || hit.kind == engine::PickKind::Sample) << toString(hit.kind);
  EXPECT_EQ(hit.pixel, glm::ivec2(2, 1));
  EXPECT_TRUE(ui_->clickScene(*frame_, pick));
  EXPECT_EQ(*live_->sceneOptions.selectedPixel, glm::ivec2(2, 1));
  // Through a screen quad along the virtual camera's own ray of pixel (0, 0), from just in front
  // of the screen (at the eye every ray's pick radius overlaps).
  glm::vec3 o, d;
  Tracer::pixelRay(scene.virtualScreen.camera, scene.virtualScreen.width, scene.virtualScreen.height, 0, 0, o, d);
  const engine::ScenePick quad = live_->pick(o + 0.8f * scene.virtualScreen.screenDistance * d, d);
  EXPECT_TRUE(quad.kind == engine::PickKind::ScreenPixel || quad.kind == engine::PickKind::Ray) << toString(quad.kind);
  EXPECT_EQ(quad.pixel, glm::ivec2(0, 0));
}

TEST_F(UiPanels, RayCalculationTableEqualsTheTracersRay) {
  headless_->click(*ui_, *frame_, at("Controls/Compositing/Average"));
  headless_->click(*ui_, *frame_, at("Preview/pixel 1,1"));
  idle();
  const RayCalculation* calc = ui_->shownCalculation();
  ASSERT_NE(calc, nullptr);
  // The same scene, saved and loaded back as `vvrt trace --scene` would, through the CPU tracer.
  const fs::path scenePath = outputDir() / "trace_scene.json";
  saveScene(scenePath.string(), live_->session.scene());
  const Scene scene = loadScene(scenePath.string());
  const Volume volume = loadSceneVolume(scene.volume);
  const Tracer tracer(volume, scene.transferFunction, scene.render, scene.model);
  const VirtualScreen& vs = scene.virtualScreen;
  const RayRecord ray = tracer.tracePixel(vs.camera, vs.width, vs.height, 1, 1);
  ASSERT_EQ(ray.samples.size(), calc->rows.size());
  ASSERT_FALSE(calc->rows.empty());
  for (std::size_t k = 0; k < ray.samples.size(); ++k) {
    const RayCalculationRow& row = calc->rows[k];
    const SampleRecord& sample = ray.samples[k];
    EXPECT_FLOAT_EQ(row.t, sample.t) << k;
    EXPECT_FLOAT_EQ(row.density, sample.density) << k;
    EXPECT_FLOAT_EQ(row.alpha, sample.alpha) << k;
    EXPECT_FLOAT_EQ(row.O, sample.A) << k;
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(row.C[c], sample.C[c]) << k;
  }
  for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(calc->pixelColor[c], ray.pixel[c]);
}

TEST_F(UiPanels, ATutorialStepCompletesWhenItsActionIsDoneAndNotBefore) {
  Tutorial& t = ui_->tutorial();
  // "Watching the rays": switch "one pixel after another".
  int level = -1, step = -1;
  for (int l = 0; l < int(t.levels().size()); ++l) {
    for (int s = 0; s < int(t.levels()[std::size_t(l)].steps.size()); ++s) {
      if (t.levels()[std::size_t(l)].steps[std::size_t(s)].id == "rays.animate") level = l, step = s;
    }
  }
  ASSERT_GE(level, 0);
  ASSERT_TRUE(t.goTo(level, step, ui_->tutorialState(*frame_)));
  idle(4);
  EXPECT_FALSE(t.currentCompleted());
  // Other actions do not complete it.
  headless_->click(*ui_, *frame_, at("Controls/Lighting"));
  idle();
  EXPECT_FALSE(t.currentCompleted());
  headless_->click(*ui_, *frame_, at("Controls/Sequential"));
  idle();
  EXPECT_TRUE(t.currentCompleted());
  headless_->savePng((outputDir() / "tutorial_done.png").string());
}

TEST_F(UiPanels, AFailedLoadShowsItsMessageAndKeepsTheVolume) {
  const std::string before = live_->session.volume().name;
  VolumeSource bad;
  bad.source = (outputDir() / "does_not_exist.nrrd").string();
  ui_->loadVolume(bad);
  ui_->finishWork(*frame_);
  idle();
  EXPECT_EQ(live_->session.volume().name, before);
  EXPECT_TRUE(ui_->lastMessageIsError());
  EXPECT_NE(ui_->lastMessage().find("does_not_exist"), std::string::npos) << ui_->lastMessage();
  // A good one replaces it and brings its preset.
  VolumeSource good;
  good.source = "builtin:buckyball";
  good.builtinDims = glm::ivec3(16);
  ui_->loadVolume(good);
  ui_->finishWork(*frame_);
  EXPECT_EQ(live_->session.scene().volume.source, "builtin:buckyball");
  EXPECT_FALSE(ui_->lastMessageIsError()) << ui_->lastMessage();
}

TEST_F(UiPanels, ALiveViewThatCannotBeDrawnIsSaidOnceAsAnError) {
  frame_->liveViewProblem = "the raycasting shader did not build: volume_pass.frag: 0:1: syntax error";
  idle();
  EXPECT_TRUE(ui_->lastMessageIsError());
  EXPECT_NE(ui_->lastMessage().find("live view is off"), std::string::npos) << ui_->lastMessage();
  EXPECT_NE(ui_->lastMessage().find("volume_pass.frag"), std::string::npos) << ui_->lastMessage();
  // Said once: a later message is not overwritten while the problem stays.
  VolumeSource good;
  good.source = "builtin:buckyball";
  good.builtinDims = glm::ivec3(16);
  ui_->loadVolume(good);
  ui_->finishWork(*frame_);
  idle();
  EXPECT_EQ(ui_->lastMessage().find("live view is off"), std::string::npos) << ui_->lastMessage();
}

TEST_F(UiPanels, OpenFileLoadsATypedOrChosenFileOnTheWorkerAndABadOneKeepsTheVolume) {
  const fs::path dir = outputDir() / "open_file";
  fs::remove_all(dir);
  fs::create_directories(dir);
  writeBallNrrd(dir / "ball8.nrrd", 8);
  writeBallNrrd(dir / "ball6.nrrd", 6);
  { std::ofstream(dir / "broken.nrrd") << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 8 8\n\n"; }
  { std::ofstream(dir / "notes.txt") << "not a volume\n"; }
  idle(2, Panel::Controls);
  // Dataset ▸ Open file... shows the path field and the file list.
  EXPECT_FALSE(ui_->item("Controls/Open path").has_value());
  headless_->click(*ui_, *frame_, at("Controls/Dataset"), Panel::Controls);
  idle(1, Panel::Controls);
  headless_->click(*ui_, *frame_, at("Controls/Open file"), Panel::Controls);
  idle(1, Panel::Controls);
  ASSERT_TRUE(ui_->item("Controls/Open path").has_value());

  // A typed path and Enter: loaded on the worker (still working when the frame is over).
  type("Controls/Open path", (dir / "ball8.nrrd").string(), Panel::Controls, true);
  EXPECT_TRUE(ui_->busy());
  ui_->finishWork(*frame_);
  idle(2, Panel::Controls);
  EXPECT_EQ(live_->session.volume().dims(), glm::ivec3(8)) << ui_->lastMessage();
  EXPECT_FALSE(ui_->lastMessageIsError()) << ui_->lastMessage();
  EXPECT_EQ(live_->session.scene().volume.source, (dir / "ball8.nrrd").string());

  // The list shows the folder's volumes, not its other files.
  EXPECT_TRUE(ui_->item("Controls/File/ball6.nrrd").has_value());
  EXPECT_TRUE(ui_->item("Controls/File/broken.nrrd").has_value());
  EXPECT_FALSE(ui_->item("Controls/File/notes.txt").has_value());

  // A double-click on a bad file: its message, and the volume stays.
  headless_->doubleClick(*ui_, *frame_, at("Controls/File/broken.nrrd"), Panel::Controls);
  ui_->finishWork(*frame_);
  idle(2, Panel::Controls);
  EXPECT_TRUE(ui_->lastMessageIsError());
  EXPECT_NE(ui_->lastMessage().find("broken.nrrd"), std::string::npos) << ui_->lastMessage();
  EXPECT_EQ(live_->session.volume().dims(), glm::ivec3(8));
  EXPECT_EQ(live_->session.scene().volume.source, (dir / "ball8.nrrd").string());

  // A click puts a file into the path field (nothing loads); Open loads it.
  headless_->click(*ui_, *frame_, at("Controls/File/ball6.nrrd"), Panel::Controls);
  EXPECT_FALSE(ui_->busy());
  idle(1, Panel::Controls);
  headless_->click(*ui_, *frame_, at("Controls/Open"), Panel::Controls);
  EXPECT_TRUE(ui_->busy());
  ui_->finishWork(*frame_);
  idle(2, Panel::Controls);
  EXPECT_EQ(live_->session.volume().dims(), glm::ivec3(6)) << ui_->lastMessage();
  EXPECT_FALSE(ui_->lastMessageIsError()) << ui_->lastMessage();
  headless_->savePng((outputDir() / "open_file.png").string());
}

// Open file... on a DICOM folder: the header's facts before anything loads, the folder's series
// to pick from, and Open loads the picked one; a 4-D file brings a Frame slider that loads the
// volume it is let go at, keeping the transfer function.
TEST_F(UiPanels, OpenShowsAFoldersHeaderFactsAndItsSeriesAndAFrameSliderSteps4D) {
  const fs::path dir = outputDir() / "open_dicom";
  fs::remove_all(dir);
  const fs::path study = dir / "study";
  fs::create_directories(study);
  const auto series = [&](const std::string& uid, const std::string& description, int slices, int size) {
    for (int z = 0; z < slices; ++z) {
      test::DicomSlice s;
      s.seriesUid = uid;
      s.description = description;
      s.rows = s.columns = size;
      s.bitsStored = 12;
      s.slope = 1;
      s.intercept = -1024;
      std::vector<std::uint16_t> pixels;
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
          const glm::vec3 d = (glm::vec3(x, y, z * size / slices) + 0.5f) / float(size) - 0.5f;
          pixels.push_back(std::uint16_t(glm::length(d) < 0.35f ? 2000 : 24));
        }
      s.pixels = test::littleEndianBytes(pixels);
      s.position = glm::dvec3(0, 0, 2.0 * z);
      s.pixelSpacing = glm::dvec2(1.0);
      s.instance = z + 1;
      test::writeDicomSlice((study / (description + std::to_string(z) + ".dcm")).string(), s);
    }
  };
  series("1.2.826.0.1.3680043.10.77.1", "ball", 8, 16);
  {
    std::ofstream out(study / "a_run.nrrd", std::ios::binary);
    out << "NRRD0004\ntype: uint8\ndimension: 4\nsizes: 6 6 6 3\nencoding: raw\n\n";
    for (int f = 0; f < 3; ++f)
      for (int i = 0; i < 216; ++i) out.put(char(40 * (f + 1)));
  }
  series("1.2.826.0.1.3680043.10.77.2", "scout", 2, 12);
  idle(2, Panel::Controls);
  headless_->click(*ui_, *frame_, at("Controls/Dataset"), Panel::Controls);
  idle(1, Panel::Controls);
  headless_->click(*ui_, *frame_, at("Controls/Open file"), Panel::Controls);
  idle(1, Panel::Controls);
  type("Controls/Open path", study.string(), Panel::Controls);
  ui_->finishWork(*frame_);
  idle(2, Panel::Controls);
  // Two series: both listed, nothing loaded yet.
  ASSERT_TRUE(ui_->item("Controls/Header facts").has_value());
  ASSERT_TRUE(ui_->item("Controls/Series 0").has_value());
  ASSERT_TRUE(ui_->item("Controls/Series 1").has_value());
  const glm::ivec3 before = live_->session.volume().dims();
  headless_->click(*ui_, *frame_, at("Controls/Series 0"), Panel::Controls);
  ui_->finishWork(*frame_);
  idle(2, Panel::Controls);
  EXPECT_EQ(live_->session.volume().dims(), before);  // picking reads the header only
  headless_->savePng((outputDir() / "open_dicom_facts.png").string());
  headless_->click(*ui_, *frame_, at("Controls/Open"), Panel::Controls);
  ui_->finishWork(*frame_);
  idle(2, Panel::Controls);
  EXPECT_FALSE(ui_->lastMessageIsError()) << ui_->lastMessage();
  EXPECT_EQ(live_->session.volume().dims(), glm::ivec3(16, 16, 8)) << ui_->lastMessage();
  EXPECT_EQ(live_->session.scene().volume.hints.series, std::optional<std::string>("1.2.826.0.1.3680043.10.77.1"));
  EXPECT_FALSE(ui_->item("Controls/Frame").has_value());  // 3-D: no slider

  // A 4-D NRRD of 3 volumes in the same folder (a file the DICOM scan skips): the slider
  // appears; let go at volume 2, volume 2 loads.
  headless_->doubleClick(*ui_, *frame_, at("Controls/File/a_run.nrrd"), Panel::Controls);
  ui_->finishWork(*frame_);
  idle(2, Panel::Controls);
  ASSERT_EQ(live_->session.volume().frameCount, 3) << ui_->lastMessage();
  ASSERT_TRUE(ui_->item("Controls/Frame").has_value());
  const TransferFunction tf = live_->session.scene().transferFunction;
  const ItemRect slider = *ui_->item("Controls/Frame");
  headless_->drag(*ui_, *frame_, slider.centre(), glm::vec2(slider.max.x - 2.0f, slider.centre().y), 6,
                  Panel::Controls);
  ui_->finishWork(*frame_);
  idle(2, Panel::Controls);
  EXPECT_EQ(live_->session.volume().frame, 2) << ui_->lastMessage();
  EXPECT_FLOAT_EQ(live_->session.volume().density(0, 0, 0), 120.0f / 255.0f);
  EXPECT_EQ(live_->session.scene().transferFunction.toJson(), tf.toJson());  // kept
  EXPECT_NE(ui_->lastMessage().find("volume 2 of 3"), std::string::npos) << ui_->lastMessage();
  headless_->savePng((outputDir() / "open_frame_slider.png").string());
}

TEST_F(UiPanels, PerformanceEstimatesSamplesAndItsErrorFallsWithTheStep) {
  frame_->liveViewSize = glm::ivec2(200, 100);
  frame_->dt = 0.6;  // the estimate refreshes at most twice a second
  auto setStep = [&](float step) {
    RenderSettings r = live_->session.scene().render;
    r.stepVoxels = step;
    r.opacityCorrection = true;
    r.earlyTermination = false;
    live_->session.setRenderSettings(r);
    idle(2, Panel::Performance);
  };
  // Samples per ray follow the step: half the step, about twice the samples.
  setStep(1.0f);
  const double coarse = ui_->samplesPerRayEstimate();
  setStep(0.5f);
  const double fine = ui_->samplesPerRayEstimate();
  ASSERT_GT(coarse, 1.0);
  EXPECT_NEAR(fine / coarse, 2.0, 0.3) << coarse << " -> " << fine;
  // Samples per second: the live view's rays × samples per ray ÷ the frame time.
  const double frameMs = ui_->tutorialState(*frame_).stats.frameMs;
  ASSERT_GT(frameMs, 0.0);
  EXPECT_NEAR(ui_->samplesPerSecondEstimate(*frame_), 200.0 * 100.0 * fine / (frameMs / 1000.0), 1.0);
  renderScale_ = 0.5f;  // a quarter of the rays
  EXPECT_NEAR(ui_->samplesPerSecondEstimate(*frame_), 100.0 * 50.0 * fine / (frameMs / 1000.0), 1.0);
  renderScale_ = 1.0f;
  frame_->dt = 1.0 / 60.0;

  // Measure error on the worker: the error against the converged image falls with the step.
  auto measure = [&](float step) {
    setStep(step);
    headless_->click(*ui_, *frame_, at("Performance/Measure error"), Panel::Performance);
    EXPECT_TRUE(ui_->busy());
    ui_->finishWork(*frame_);
    idle(2, Panel::Performance);
    EXPECT_TRUE(ui_->item("Performance/error").has_value());
    const auto& m = ui_->lastErrorMeasurement();
    EXPECT_TRUE(m.has_value());
    return m ? m->error.rmse : -1.0;
  };
  const double big = measure(3.0f), medium = measure(1.0f), none = measure(0.1f);
  EXPECT_GT(big, medium) << "step 3: " << big << ", step 1: " << medium;
  EXPECT_GT(medium, none);
  EXPECT_GT(big, 1.0 / 255.0);
  EXPECT_EQ(none, 0.0);  // step 0.1 is the reference itself
  ASSERT_TRUE(ui_->lastErrorMeasurement().has_value());
  EXPECT_FLOAT_EQ(ui_->lastErrorMeasurement()->referenceStep, 0.1f);
  headless_->savePng((outputDir() / "performance_measured.png").string());
}

TEST_F(UiPanels, ScenarioStartAndCheckRunOnTheWorkerAndKeepTheResult) {
  // The "fewer samples with early termination" case of the model's tests: a Marschner-Lobb
  // volume turning opaque above 0.5, step 0.25.
  VolumeSource source;
  source.source = "builtin:marschner-lobb";
  source.builtinDims = glm::ivec3(32);
  ui_->loadVolume(source);
  ui_->finishWork(*frame_);
  live_->session.setTransferFunction(
      TransferFunction({ControlPoint{0.0f, {1, 1, 1, 0}}, ControlPoint{0.35f, {1, 1, 1, 0}},
                        ControlPoint{0.5f, {1, 0.8f, 0.6f, 1}}, ControlPoint{1.0f, {1, 0.8f, 0.6f, 1}}}));
  RenderSettings r = live_->session.scene().render;
  r.stepVoxels = 0.25f;
  r.earlyTermination = false;
  live_->session.setRenderSettings(r);
  idle(2, Panel::Tutorial);
  headless_->click(*ui_, *frame_, at("Tutorial/tab Scenarios"), Panel::Tutorial);
  idle(1, Panel::Tutorial);
  headless_->click(*ui_, *frame_, at("Scenario/choose"), Panel::Tutorial);
  idle(1, Panel::Tutorial);
  headless_->click(*ui_, *frame_, at("Scenario/item fewer-samples-ert"), Panel::Tutorial);
  idle(1, Panel::Tutorial);
  ASSERT_FALSE(ui_->scenarioStarted());

  // Start renders the reference on the worker: the frame that pressed it shows "starting...".
  headless_->click(*ui_, *frame_, at("Scenario/Start"), Panel::Tutorial);
  EXPECT_TRUE(ui_->scenarioWorking());
  EXPECT_TRUE(ui_->item("Scenario/working").has_value());
  ui_->finishWork(*frame_);
  idle(1, Panel::Tutorial);
  ASSERT_TRUE(ui_->scenarioStarted()) << ui_->lastMessage();
  EXPECT_FALSE(ui_->scenarioResult().has_value());
  EXPECT_NE(ui_->scenarioWorkerThread(), std::this_thread::get_id());

  // Check with nothing changed: on the worker, "checking...", then not passed.
  headless_->click(*ui_, *frame_, at("Scenario/Check"), Panel::Tutorial);
  EXPECT_TRUE(ui_->scenarioWorking());
  EXPECT_TRUE(ui_->item("Scenario/working").has_value());
  ui_->finishWork(*frame_);
  idle(2, Panel::Tutorial);
  ASSERT_TRUE(ui_->scenarioResult().has_value());
  EXPECT_FALSE(ui_->scenarioResult()->passed) << ui_->scenarioResult()->message;
  EXPECT_NEAR(ui_->scenarioResult()->speedup, 1.0, 1e-9);
  EXPECT_TRUE(ui_->item("Scenario/result").has_value());
  EXPECT_NE(ui_->scenarioWorkerThread(), std::this_thread::get_id());

  // Early ray termination on (the Ray caster tab), then Check again: passes, and the verdict stays.
  idle(2, Panel::Controls);
  headless_->click(*ui_, *frame_, at("Controls/Early ray termination"), Panel::Controls);
  ASSERT_TRUE(live_->session.scene().render.earlyTermination);
  idle(2, Panel::Tutorial);
  headless_->click(*ui_, *frame_, at("Scenario/Check"), Panel::Tutorial);
  EXPECT_TRUE(ui_->item("Scenario/working").has_value());
  ui_->finishWork(*frame_);
  idle(5, Panel::Tutorial);
  ASSERT_TRUE(ui_->scenarioResult().has_value());
  EXPECT_TRUE(ui_->scenarioResult()->passed) << ui_->scenarioResult()->message;
  EXPECT_GE(ui_->scenarioResult()->speedup, 1.5);
  EXPECT_FALSE(ui_->scenarioWorking());
  EXPECT_TRUE(ui_->item("Scenario/result").has_value());
  headless_->savePng((outputDir() / "scenario_checked.png").string());

  // Choosing another scenario drops the run and its verdict.
  headless_->click(*ui_, *frame_, at("Scenario/choose"), Panel::Tutorial);
  idle(1, Panel::Tutorial);
  headless_->click(*ui_, *frame_, at("Scenario/item faster"), Panel::Tutorial);
  idle(1, Panel::Tutorial);
  EXPECT_FALSE(ui_->scenarioStarted());
  EXPECT_FALSE(ui_->scenarioResult().has_value());
}

TEST_F(UiPanels, RenderImageRunsOnTheWorkerAndSaves) {
  idle(2, Panel::RenderImage);
  headless_->click(*ui_, *frame_, at("Image/Render"), Panel::RenderImage);
  ui_->finishWork(*frame_);
  idle(2, Panel::RenderImage);
  ASSERT_EQ(ui_->renderedImage().width, 400);
  EXPECT_TRUE(ui_->item("Image/image").has_value());
  headless_->savePng((outputDir() / "render_image.png").string());
}

TEST_F(UiPanels, SceneSavesAndLoadsTheWholeState) {
  const std::string path = (outputDir() / "state.json").string();
  RenderSettings r = live_->session.scene().render;
  r.compositing = Compositing::First;
  r.isoValue = 0.3f;
  live_->session.setRenderSettings(r);
  Scene saved = live_->session.scene();
  saveScene(path, saved);
  r.compositing = Compositing::Average;
  live_->session.setRenderSettings(r);
  idle(2, Panel::SceneFile);
  // Type the path into the field, then press Load.
  headless_->click(*ui_, *frame_, at("Scene/Path"), Panel::SceneFile);
  ScriptedInput in;
  in.mouse = at("Scene/Path");
  in.ctrl = true;
  in.text = "";
  for (int i = 0; i < 40; ++i) {
    ScriptedInput bs = in;
    bs.ctrl = false;
    bs.backspace = i % 2 == 0;
    headless_->frame(*ui_, *frame_, bs, Panel::SceneFile);
  }
  ScriptedInput typed;
  typed.mouse = in.mouse;
  typed.text = path;
  headless_->frame(*ui_, *frame_, typed, Panel::SceneFile);
  idle(1, Panel::SceneFile);
  headless_->click(*ui_, *frame_, at("Scene/Load"), Panel::SceneFile);
  ui_->finishWork(*frame_);
  EXPECT_EQ(live_->session.scene().render.compositing, Compositing::First) << ui_->lastMessage();
  EXPECT_FLOAT_EQ(live_->session.scene().render.isoValue, 0.3f);
}

// File ▸ Open mesh… and Scene ▸ Export glTF: the scene tab opens a typed mesh (Enter), lists it,
// overrides its colour and removes it, each reaching the live scene's meshes at once; a bad file
// leaves a message and the list as it was; Export glTF writes a file the validator passes, with
// the mesh in its override colour; Save scene writes the list.
TEST_F(UiPanels, SceneTabOpensRecoloursAndRemovesMeshesAndExportsGltf) {
  test::GltfFile file;
  test::GltfPrimitive box = test::flatBox(glm::vec3(-0.2f), glm::vec3(0.2f));
  box.baseColour = glm::vec4(0.9f, 0.2f, 0.1f, 1.0f);
  file.meshes.push_back({box});
  file.nodes.push_back(test::GltfNode{0, {}, {}, {}, {}, {}});
  const std::string glb = (outputDir() / "ui_box.glb").string(), out = (outputDir() / "ui_export.glb").string();
  file.writeGlb(glb);
  fs::remove(out);
  auto clear = [&](const std::string& key) {  // the scene path's default, vvrt_scene.json (15 characters)
    headless_->click(*ui_, *frame_, at(key), Panel::SceneFile);
    for (int i = 0; i < 2 * 20; ++i) {
      ScriptedInput bs;
      bs.mouse = at(key);
      bs.backspace = i % 2 == 0;
      headless_->frame(*ui_, *frame_, bs, Panel::SceneFile);
    }
  };
  idle(2, Panel::SceneFile);
  EXPECT_EQ(ui_->openedMeshCount(), 0u);
  type("Scene/Mesh path", glb, Panel::SceneFile, true);
  ASSERT_EQ(live_->meshes().size(), 1u) << ui_->lastMessage();
  EXPECT_NE(ui_->lastMessage().find("Opened " + glb), std::string::npos) << ui_->lastMessage();
  EXPECT_EQ(ui_->openedMeshCount(), 1u);
  EXPECT_EQ(live_->meshes()[0].parts[0].baseColour, box.baseColour);
  EXPECT_EQ(live_->meshes()[0].triangleCount(), 12u);
  idle(1, Panel::SceneFile);
  headless_->click(*ui_, *frame_, at("Scene/mesh 0 override"), Panel::SceneFile);
  ASSERT_EQ(live_->meshes().size(), 1u);
  EXPECT_EQ(glm::vec3(live_->meshes()[0].parts[0].baseColour), glm::vec3(0.8f)) << "the override's colour";
  // A bad file: the message names it, the list stays (the field was emptied by the good open).
  type("Scene/Mesh path", glb + ".missing", Panel::SceneFile, true);
  EXPECT_TRUE(ui_->lastMessageIsError());
  EXPECT_NE(ui_->lastMessage().find(glb + ".missing"), std::string::npos) << ui_->lastMessage();
  EXPECT_EQ(live_->meshes().size(), 1u);
  // Export glTF: the file reads back with the mesh in its override colour and passes the validator.
  type("Scene/glTF path", out, Panel::SceneFile);
  headless_->click(*ui_, *frame_, at("Scene/Export glTF"), Panel::SceneFile);
  EXPECT_FALSE(ui_->lastMessageIsError()) << ui_->lastMessage();
  const MeshAsset back = loadMeshAsset(out);
  std::size_t grey = 0;
  for (const MeshPart& p : back.parts) grey += glm::vec3(p.baseColour) == glm::vec3(0.8f) ? p.triangleCount() : 0;
  EXPECT_EQ(grey, 12u);
  const test::GltfValidation v = test::validateGltf(out);
  if (v.ran) EXPECT_EQ(v.exitCode, 0) << v.report;
  else std::cout << "[  SKIPPED ] the glTF-Validator part: " << v.report << "\n";
  // Scene ▸ Export glTF (the full layout's menu bar) writes the same file at once.
  fs::remove(out);
  idle(2);
  headless_->click(*ui_, *frame_, at("Menu/Scene"));
  idle(1);
  headless_->click(*ui_, *frame_, at("Menu/Scene/Export glTF"));
  EXPECT_TRUE(fs::exists(out)) << ui_->lastMessage();
  // Save scene writes the list; Remove empties it.
  const std::string saved = (outputDir() / "ui_meshes.json").string();
  idle(2, Panel::SceneFile);
  clear("Scene/Path");
  type("Scene/Path", saved, Panel::SceneFile);
  headless_->click(*ui_, *frame_, at("Scene/Save"), Panel::SceneFile);
  const Scene written = loadScene(saved);
  ASSERT_EQ(written.meshes.size(), 1u) << ui_->lastMessage();
  EXPECT_EQ(written.meshes[0].colour, std::optional<glm::vec3>(glm::vec3(0.8f)));
  headless_->click(*ui_, *frame_, at("Scene/mesh 0 remove"), Panel::SceneFile);
  EXPECT_TRUE(live_->meshes().empty());
  EXPECT_EQ(ui_->openedMeshCount(), 0u);
  // Load scene brings the file's mesh back, as the file places and colours it: drawn, listed,
  // and the session's placements (what the gizmo moves) are the file's.
  headless_->click(*ui_, *frame_, at("Scene/Load"), Panel::SceneFile);
  ui_->finishWork(*frame_);
  idle(2, Panel::SceneFile);
  EXPECT_FALSE(ui_->lastMessageIsError()) << ui_->lastMessage();
  ASSERT_EQ(live_->meshes().size(), 1u) << ui_->lastMessage();
  EXPECT_EQ(glm::vec3(live_->meshes()[0].parts[0].baseColour), glm::vec3(0.8f));
  EXPECT_EQ(ui_->openedMeshCount(), 1u);
  ASSERT_EQ(live_->session.scene().meshes.size(), 1u);
  EXPECT_EQ(live_->session.scene().meshes[0].file, written.meshes[0].file);
}

// The panel as the headset's UI points at it (desktop_ui_extension.cpp): its quad among the
// scene's world textures, the ray's hit found by the scene's one query (LiveScene::pick).
PanelPointerHit pointAt(WorldPanel& panel, engine::LiveScene& live, glm::vec3 from, glm::vec3 direction, bool select,
                        bool squeeze) {
  live.worldTextures = {{panel.texture(), panel.quadTransform()}};
  return panel.pointer(live, 0, from, direction, select, squeeze);
}

TEST_F(UiPanels, AWorldPanelTakesAPointerRayClick) {
  std::string error;
  std::unique_ptr<WorldPanel> panel = WorldPanel::create({900, 700}, {0.9f, 0.7f}, error);
  ASSERT_NE(panel, nullptr) << error;
  panel->placeInFront(glm::vec3(0, 1.5f, 0), glm::vec3(0, 0, -1), 1.0f);
  UiFrame f{*live_};
  panel->render(*ui_, f);  // lays out the tabs; Controls is the first
  panel->render(*ui_, f);
  const std::optional<ItemRect> box = ui_->item("Controls/Show live preview");
  ASSERT_TRUE(box.has_value());
  // The checkbox's pixel → a point on the quad → a ray from a hand 40 cm in front of it.
  const glm::vec2 px = box->min + glm::vec2(8, 8);
  const glm::mat4 q = panel->quadTransform();
  const glm::vec2 uv(px.x / 900.0f * 2.0f - 1.0f, 1.0f - px.y / 700.0f * 2.0f);
  const glm::vec3 target = glm::vec3(q * glm::vec4(uv, 0, 1));
  const glm::vec3 hand = target + glm::vec3(0.1f, -0.2f, 0.4f);
  const bool before = live_->sceneOptions.showPreview;
  const PanelPointerHit hit = pointAt(*panel, *live_, hand, target - hand, false, false);
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.pixel.x, px.x, 1.0f);
  EXPECT_NEAR(hit.pixel.y, px.y, 1.0f);
  panel->render(*ui_, f);
  pointAt(*panel, *live_, hand, target - hand, true, false);
  panel->render(*ui_, f);
  pointAt(*panel, *live_, hand, target - hand, false, false);
  panel->render(*ui_, f);
  EXPECT_NE(live_->sceneOptions.showPreview, before);
  // One query: a mesh between the hand and the panel takes the ray, and the panel is not hit
  // through it (its own ray/quad test would have been).
  {
    MeshPart plate;
    const glm::vec3 mid = 0.5f * (hand + target), n = glm::normalize(target - hand);
    const glm::vec3 r = glm::normalize(glm::cross(n, glm::vec3(0, 1, 0))), u = glm::cross(r, n);
    for (const glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
      plate.positions.push_back(mid + 0.03f * (c.x * r + c.y * u));
      plate.normals.push_back(-n);
    }
    plate.indices = {0, 1, 2, 0, 2, 3};
    MeshAsset asset;
    asset.name = "plate";
    asset.parts.push_back(plate);
    live_->setMeshes({asset});
    EXPECT_FALSE(pointAt(*panel, *live_, hand, target - hand, false, false).hit) << "hit through the mesh";
    live_->setMeshes({});
    EXPECT_TRUE(pointAt(*panel, *live_, hand, target - hand, false, false).hit);
  }
  // Squeeze grabs the quad and carries it with the ray.
  const glm::vec3 centre(panel->pose()[3]);
  pointAt(*panel, *live_, hand, target - hand, false, true);
  EXPECT_TRUE(panel->grabbed());
  pointAt(*panel, *live_, hand + glm::vec3(0.3f, 0, 0), target - hand, false, true);
  EXPECT_NEAR(glm::vec3(panel->pose()[3]).x - centre.x, 0.3f, 0.05f);
  pointAt(*panel, *live_, hand, target - hand, false, false);
  EXPECT_FALSE(panel->grabbed());
  // The texture holds the panels.
  const std::vector<std::uint8_t> rgb = panel->target().readPixelsRgb8();
  writePngRgb8((outputDir() / "world_panel.png").string(), 900, 700, rgb);
  EXPECT_GT(distinctColours(rgb), 20u);
}

TEST_F(UiPanels, AWorldPanelDrawsACursorWhereThePointerIsAndStandsWhereItsGlyphsAreLegible) {
  std::string error;
  std::unique_ptr<WorldPanel> panel = WorldPanel::create({960, 720}, {0.64f, 0.48f}, error);
  ASSERT_NE(panel, nullptr) << error;
  // Legibility: 14 eye pixels per glyph at the reading distance, within arm's reach.
  EXPECT_GE(panel->glyphTexels(), 13.0f);
  for (float perRadian : {557.0f, 814.0f, 1114.0f}) {  // 1024² and 2048² at ±45°, a Quest 2's 1832 px
    const float d = panel->readingDistance(perRadian);
    EXPECT_GE(d, 0.4f);
    EXPECT_LE(d, 1.0f);
    EXPECT_GE(panel->glyphEyePixels(d, perRadian), 13.5f) << perRadian << " px/rad at " << d << " m";
  }
  EXPECT_FLOAT_EQ(panel->readingDistance(139.0f), 0.4f) << "a 256² eye: as close as pointing allows";
  // Upright under a Z-up room: the quad's up is +Z, its normal faces the viewer.
  panel->placeInFront(glm::vec3(0, 0, 1.5f), glm::vec3(0, -1, 0), 0.6f, glm::vec3(0, 0, 1));
  EXPECT_LT(glm::distance(glm::vec3(panel->pose()[1]), glm::vec3(0, 0, 1)), 1e-5f);
  EXPECT_LT(glm::distance(glm::vec3(panel->pose()[2]), glm::vec3(0, 1, 0)), 1e-5f);
  // The cursor: a pointer on the panel changes the texture around where it points (drawn by
  // ImGui into the panel's image), and nowhere far from it.
  UiFrame f{*live_};
  const glm::mat4 q = panel->quadTransform();
  const glm::vec2 px(700, 600);  // lower right: below the tabs' widgets
  const glm::vec3 target = glm::vec3(q * glm::vec4(px.x / 960.0f * 2 - 1, 1 - px.y / 720.0f * 2, 0, 1));
  const glm::vec3 hand = target + glm::vec3(0.05f, 0.4f, 0.05f);
  pointAt(*panel, *live_, hand, hand - target, false, false);  // pointing away: misses the quad
  panel->render(*ui_, f);
  panel->render(*ui_, f);
  const std::vector<std::uint8_t> without = panel->target().readPixelsRgb8();
  ASSERT_TRUE(pointAt(*panel, *live_, hand, target - hand, false, false).hit);
  panel->render(*ui_, f);
  const std::vector<std::uint8_t> with = panel->target().readPixelsRgb8();
  writePngRgb8((outputDir() / "world_panel_cursor.png").string(), 960, 720, with);
  int near = 0, far = 0;
  for (int y = 0; y < 720; ++y) {
    for (int x = 0; x < 960; ++x) {
      const std::size_t i = (std::size_t(y) * 960 + std::size_t(x)) * 3;  // row 0 at the top
      const int d = std::abs(int(with[i]) - int(without[i])) + std::abs(int(with[i + 1]) - int(without[i + 1])) +
                    std::abs(int(with[i + 2]) - int(without[i + 2]));
      if (d < 60) continue;
      const bool close = x >= int(px.x) - 2 && x <= int(px.x) + 24 && y >= int(px.y) - 2 && y <= int(px.y) + 30;
      (close ? near : far) += 1;
    }
  }
  EXPECT_GT(near, 40) << "no cursor drawn at the pointer";
  EXPECT_LT(far, near) << "the pointer changed the panel elsewhere (a hover?)";
}

}  // namespace
}  // namespace vvrt::ui
