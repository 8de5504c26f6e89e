// ctest-labels: ui unit
// The window's teaching defaults (ui/model/teaching_defaults.h) and the ray table's folded
// lead-in (RayCalculation::leadingEmptyRows): every bundled and procedural dataset opens with a
// step that gives 8–40 samples along the virtual camera's central ray, and the table starts at
// the first sample that adds anything.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/ui/model/ray_calculation.h"
#include "vvrt/ui/model/teaching_defaults.h"
#include "vvrt/ui/model/tf_editor.h"

namespace vvrt {
namespace {

TEST(TeachingDefaults, TheStepIsTheDiagonalOver24InQuarterVoxels) {
  EXPECT_EQ(ui::teachingStepVoxels({197, 233, 189}), 15.0f);  // √128819 = 358.9 → 14.95
  EXPECT_EQ(ui::teachingStepVoxels({64, 64, 64}), 4.5f);      // 110.85 / 24 = 4.62
  EXPECT_EQ(ui::teachingStepVoxels({256, 256, 256}), 18.5f);  // 443.4 / 24 = 18.48
  EXPECT_EQ(ui::teachingStepVoxels({2, 2, 2}), 0.25f);        // never below a quarter voxel
  EXPECT_EQ(ui::teachingStepVoxels({0, -3, 1}), 0.25f);       // nonsense dims still give a step
}

TEST(TeachingDefaults, AFinePictureIsNeverCoarserThanTheRays) {
  EXPECT_EQ(ui::finePictureStep(15.0f), ui::kFinePictureStepVoxels);
  EXPECT_EQ(ui::finePictureStep(0.2f), 0.2f);
}

struct Dataset {
  std::string source;
  Volume volume;
};

std::vector<Dataset> everyDataset() {
  std::vector<Dataset> out;
  for (const auto& e : std::filesystem::directory_iterator(VVRT_SOURCE_DIR "/assets/volumes")) {
    const std::string name = e.path().filename().string();
    if (name.find(".nii") == std::string::npos && name.find(".nrrd") == std::string::npos) continue;
    VolumeSource src;
    src.source = e.path().string();
    out.push_back({src.source, loadSceneVolume(src)});
  }
  for (const BuiltinInfo& b : builtinVolumes()) out.push_back({"builtin:" + b.name, makeBuiltinVolume(b.name)});
  return out;
}

TEST(TeachingDefaults, EveryDatasetOpensWith8To40SamplesAlongTheCentralRay) {
  const Scene scene = defaultScene(VVRT_SOURCE_DIR "/assets");
  const Camera& cam = scene.virtualScreen.camera;
  const std::vector<Dataset> datasets = everyDataset();
  ASSERT_GE(datasets.size(), 3u);
  for (const Dataset& d : datasets) {
    RenderSettings s = scene.render;
    s.stepVoxels = ui::teachingStepVoxels(d.volume.dims());
    s.earlyTermination = false;  // count every sample the ray takes through the box
    const Tracer tracer(d.volume, TransferFunction::preset("mri"), s, scene.model);
    const RayRecord r = tracer.trace(cam.eye, glm::normalize(cam.target - cam.eye));
    ASSERT_TRUE(r.hitBox) << d.source;
    EXPECT_GE(r.segments, 8) << d.source << " at step " << s.stepVoxels;
    EXPECT_LE(r.segments, 40) << d.source << " at step " << s.stepVoxels;
    std::cout << d.source << ": step " << s.stepVoxels << ", " << r.segments << " samples\n";
  }
}

TEST(RayTable, TheEmptyLeadInIsFoldedUpToTheFirstSampleThatMatters) {
  const Volume volume = makeBuiltinVolume("sphere", glm::ivec3(32));
  RenderSettings s;
  s.stepVoxels = 1.0f;
  const Tracer tracer(volume, TransferFunction::preset("sphere"), s);
  const RayRecord rec = tracer.trace(glm::vec3(0, 0, 2), glm::vec3(0, 0, -1));
  const ui::RayCalculation rc = ui::buildRayCalculation(rec, s, volume);
  ASSERT_GE(rc.leadingEmptyRows, 2) << "a ray into a sphere crosses empty corners of its box first";
  ASSERT_LT(rc.leadingEmptyRows, int(rc.rows.size()));
  for (int k = 0; k < rc.leadingEmptyRows; ++k) {
    const ui::RayCalculationRow& row = rc.rows[std::size_t(k)];
    EXPECT_TRUE(row.density == 0.0f || row.alpha == 0.0f) << "row " << k << " is folded but adds something";
    EXPECT_EQ(row.O, 0.0f) << k;
  }
  const ui::RayCalculationRow& first = rc.rows[std::size_t(rc.leadingEmptyRows)];
  EXPECT_TRUE(first.density > 0.0f && first.alpha > 0.0f) << "the first row shown adds nothing";

  // Maximum: only zero densities fold (a small density is a candidate for the maximum).
  s.compositing = Compositing::Maximum;
  const Tracer mip(volume, TransferFunction::preset("sphere"), s);
  const ui::RayCalculation m = ui::buildRayCalculation(mip.trace(glm::vec3(0, 0, 2), glm::vec3(0, 0, -1)), s, volume);
  for (int k = 0; k < m.leadingEmptyRows; ++k) EXPECT_EQ(m.rows[std::size_t(k)].density, 0.0f) << k;
}

TEST(RayTable, NothingFoldsWhenTheFirstSampleMattersOrTheRayIsAllEmpty) {
  const Volume volume = makeBuiltinVolume("sphere", glm::ivec3(32));
  RenderSettings s;
  const Tracer tracer(volume, TransferFunction::preset("sphere"), s);
  // Starting inside the sphere: its first sample has density.
  const ui::RayCalculation inside =
      ui::buildRayCalculation(tracer.trace(glm::vec3(0, 0, 0.05f), glm::vec3(0, 0, -1)), s, volume);
  EXPECT_EQ(inside.leadingEmptyRows, 0);
  // Through an empty corner only: the fold stops before the last row, which ends the ray.
  const ui::RayCalculation corner =
      ui::buildRayCalculation(tracer.trace(glm::vec3(0.48f, 0.48f, 2), glm::vec3(0, 0, -1)), s, volume);
  ASSERT_FALSE(corner.rows.empty());
  EXPECT_LT(corner.leadingEmptyRows, int(corner.rows.size()));
}

}  // namespace
}  // namespace vvrt
