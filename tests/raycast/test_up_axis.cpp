// The scene's up axis (up_axis.h): from the scene file, a raw sidecar, the data's RAS orientation
// or +Y, in that order; the frame the floor and the headset build on it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/up_axis.h"
#include "vvrt/raycast/volume_io.h"

namespace vvrt {
namespace {

namespace fs = std::filesystem;

void expectNear(glm::vec3 got, glm::vec3 want, float tolerance = 1e-5f) {
  EXPECT_NEAR(glm::distance(got, want), 0.0f, tolerance)
      << "got (" << got.x << ", " << got.y << ", " << got.z << "), want (" << want.x << ", " << want.y << ", " << want.z
      << ")";
}

Volume tiny() { return Volume(glm::ivec3(2), DType::UInt8); }
// A named default scene (a temporary Scene{} in the calls trips GCC 12's -Wmaybe-uninitialized).
const Scene& plain() {
  static const Scene scene;
  return scene;
}

VolumeOrientation ras(glm::mat3 axes) {
  VolumeOrientation o;
  o.known = true;
  o.space = "RAS";
  o.source = "sform (scanner)";
  o.axes = axes;
  return o;
}

TEST(UpAxis, WithoutOrientationOrSceneUpItIsPlusY) {
  const UpAxis a = resolveUpAxis(plain(), tiny());
  expectNear(a.up, glm::vec3(0, 1, 0));
  EXPECT_EQ(a.source, "default (+Y)");
}

TEST(UpAxis, RasSuperiorIsUpInTheGrid) {
  Volume v = tiny();
  // The usual MNI/NIfTI layout: index z runs inferior → superior. Up is the grid's +z.
  v.orientation = ras(glm::mat3(1.0f));
  UpAxis a = resolveUpAxis(plain(), v);
  expectNear(a.up, glm::vec3(0, 0, 1));
  EXPECT_NE(a.source.find("RAS superior (sform (scanner))"), std::string::npos) << a.source;

  // Coronal slices (index y runs superior → inferior: axes(:,1) = −S, axes(:,2) = +A): up is −y.
  v.orientation = ras(glm::mat3(glm::vec3(1, 0, 0), glm::vec3(0, 0, -1), glm::vec3(0, 1, 0)));
  expectNear(resolveUpAxis(plain(), v).up, glm::vec3(0, -1, 0));

  // An oblique (tilted 30° about x) acquisition: up is tilted back by the same angle.
  const float c = std::cos(glm::radians(30.0f)), s = std::sin(glm::radians(30.0f));
  v.orientation = ras(glm::mat3(glm::vec3(1, 0, 0), glm::vec3(0, c, s), glm::vec3(0, -s, c)));
  expectNear(resolveUpAxis(plain(), v).up, glm::vec3(0, s, c));

  // A space that is not anatomical says nothing about up.
  v.orientation.space = "scanner-xyz";
  expectNear(resolveUpAxis(plain(), v).up, glm::vec3(0, 1, 0));
}

TEST(UpAxis, TheModelTransformTurnsTheDataUpAndTheSceneFileWins) {
  Volume v = tiny();
  v.orientation = ras(glm::mat3(1.0f));
  Scene scene;
  scene.model.rotationDegrees = glm::vec3(-90, 0, 0);  // stands a Z-up grid on world +Y
  expectNear(resolveUpAxis(scene, v).up, glm::vec3(0, 1, 0));
  scene.up = glm::vec3(1, 0, 0);
  const UpAxis a = resolveUpAxis(scene, v);
  expectNear(a.up, glm::vec3(1, 0, 0));
  EXPECT_EQ(a.source, "scene file");
}

TEST(UpAxis, SceneFileUpIsAnAxisNameOrAVectorAndRoundTrips) {
  expectNear(*sceneFromJson(R"({"up": "+z"})", "s.json").up, glm::vec3(0, 0, 1));
  expectNear(*sceneFromJson(R"({"up": "-x"})", "s.json").up, glm::vec3(-1, 0, 0));
  expectNear(*sceneFromJson(R"({"up": [0, 2, 2]})", "s.json").up, glm::normalize(glm::vec3(0, 1, 1)));
  EXPECT_FALSE(sceneFromJson("{}", "s.json").up.has_value());
  const Scene s = sceneFromJson(R"({"up": [0, 0, -1]})", "s.json");
  expectNear(*sceneFromJson(sceneToJson(s), "again.json").up, glm::vec3(0, 0, -1));
  // A named default scene: GCC 12 warns (-Wmaybe-uninitialized) on a temporary Scene{} here.
  const Scene defaults;
  const Scene reread = sceneFromJson(sceneToJson(defaults), "d.json");
  EXPECT_EQ(reread.up, std::nullopt) << "absent stays absent";

  for (const char* bad :
       {R"({"up": "up"})", R"({"up": [0, 0, 0]})", R"({"up": [0, 1]})", R"({"up": null})", R"({"up": 1})"}) {
    try {
      (void)sceneFromJson(bad, "s.json");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("s.json: field 'up'"), std::string::npos) << e.what();
    }
  }
}

TEST(UpAxis, ARawSidecarGivesTheGridsUp) {
  const fs::path dir = fs::temp_directory_path() / ("vvrt_up_axis_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path raw = dir / "v_2x2x2_uint8.raw";
  std::ofstream(raw, std::ios::binary) << std::string(8, '\0');
  std::ofstream(dir / "v_2x2x2_uint8.raw.json") << R"({"up": [0, -3, 0]})";
  const Volume v = loadVolume(raw.string());
  ASSERT_TRUE(v.orientation.up.has_value());
  const UpAxis a = resolveUpAxis(plain(), v);
  expectNear(a.up, glm::vec3(0, -1, 0));
  EXPECT_EQ(a.source, "sidecar");

  std::ofstream(dir / "v_2x2x2_uint8.raw.json") << R"({"up": [0, 0, 0]})";
  try {
    (void)loadVolume(raw.string());
    ADD_FAILURE() << "a zero up was accepted";
  } catch (const VolumeError& e) {
    EXPECT_NE(std::string(e.what()).find("\"up\""), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(UpAxis, TheBundledMriIsZUp) {
  const std::string assets = std::string(VVRT_SOURCE_DIR "/assets");
  const Scene scene = defaultScene(assets);
  if (scene.volume.source.rfind("builtin:", 0) == 0) GTEST_SKIP() << "no bundled MRI under " << assets;
  const Volume v = loadSceneVolume(scene.volume);
  const UpAxis a = resolveUpAxis(scene, v);
  expectNear(a.up, glm::vec3(0, 0, 1), 1e-3f);
  EXPECT_NE(a.source.find("RAS superior"), std::string::npos) << a.source;
}

TEST(UpAxis, TheFrameIsRightHandedOrthonormalAndIdentityForPlusY) {
  const glm::mat3 y = upFrame(glm::vec3(0, 1, 0));
  for (int i = 0; i < 3; ++i) expectNear(y[i], glm::mat3(1.0f)[i]);
  for (glm::vec3 up :
       {glm::vec3(0, 0, 1), glm::vec3(0, 0, -1), glm::vec3(1, 0, 0), glm::vec3(1, 2, 3), glm::vec3(-0.2f, -1, 0.1f)}) {
    const glm::mat3 f = upFrame(up);
    expectNear(f[1], glm::normalize(up));
    EXPECT_NEAR(glm::dot(f[0], f[1]), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::length(f[0]), 1.0f, 1e-5f);
    expectNear(glm::cross(f[0], f[1]), f[2]);
  }
}

}  // namespace
}  // namespace vvrt
