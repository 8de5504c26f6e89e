// ctest-labels: unit
// Scene files (scene.h, docs/scene-format.md): save → load gives the same JSON and the same image;
// unknown fields and wrong types at every level are SceneErrors naming the field; relative paths
// resolve against the scene file's folder. Volumes are built in the test (no loadVolume).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

using nlohmann::json;

// A scene with every part away from its default, with values that are not short decimals in
// binary (so the float → JSON → float path is exercised).
Scene unusualScene() {
  Scene s;
  s.volume.source = "builtin:sphere";
  s.volume.builtinDims = glm::ivec3(20, 18, 16);
  s.transferFunction = TransferFunction(
      {ControlPoint{0.1f, {0.0f, 0.1f, 0.2f, 0.0f}}, ControlPoint{1.0f / 3.0f, {0.7f, 0.3f, 0.9f, 0.15f}},
       ControlPoint{1.0f / 3.0f, {0.2f, 0.8f, 0.1f, 0.4f}}, ControlPoint{0.95f, {1.0f, 0.95f, 0.9f, 0.7f}}});
  RenderSettings& r = s.render;
  r.compositing = Compositing::Accumulate;
  r.stepVoxels = 0.7f;
  r.earlyTermination = true;
  r.opacityCutoff = 0.93f;
  r.isoValue = 0.41f;
  r.lighting = true;
  r.opacityCorrection = true;
  r.background = glm::vec3(0.1f, 0.2f, 1.0f / 3.0f);
  r.ambient = 0.3f;
  r.diffuse = 0.6f;
  r.specular = 0.35f;
  r.shininess = 17.5f;
  r.pointLight = glm::vec3(1.5f, -2.0f, 0.7f);
  r.maxSegments = 4097;
  s.camera = Camera{glm::vec3(1.1f, -0.7f, 1.7f), glm::vec3(0.01f, 0.02f, -0.03f), glm::vec3(0.1f, 1.0f, 0.0f), 33.3f};
  s.model.translation = glm::vec3(0.05f, -0.1f, 0.02f);
  s.model.rotationDegrees = glm::vec3(10.0f, 20.0f, -30.0f);
  s.model.scale = 1.25f;
  s.imageSize = glm::ivec2(24, 17);
  s.virtualScreen.width = 5;
  s.virtualScreen.height = 4;
  s.virtualScreen.screenDistance = 0.8f;
  s.virtualScreen.camera = Camera{glm::vec3(-1.0f, 0.5f, 2.0f), glm::vec3(0.0f), glm::vec3(0, 1, 0), 50.0f};
  return s;
}

Image renderScene(const Scene& s, const Volume& v) {
  const Tracer tracer(v, s.transferFunction, s.render, s.model);
  return tracer.render(s.camera, s.imageSize.x, s.imageSize.y);
}

TEST(Scene, SaveLoadRoundTripKeepsJsonAndImage) {
  test::ScratchDir dir;
  const Volume v = test::noiseVolume(glm::ivec3(20, 18, 16));
  const Scene defaults;  // named: GCC 12 at -O2 takes a temporary Scene{}'s strings for uninitialised
  std::vector<Scene> scenes{unusualScene(), defaults};
  // A file source with every layout hint (absolute, so it survives the relative-path rule).
  Scene withFile = unusualScene();
  withFile.volume.source = dir.file("data/engine.raw");
  withFile.volume.builtinDims = glm::ivec3(0);
  withFile.volume.hints.dims = glm::ivec3(256, 256, 128);
  withFile.volume.hints.dtype = DType::UInt16;
  withFile.volume.hints.bigEndian = true;
  withFile.volume.hints.spacing = glm::vec3(1.0f, 1.0f, 1.5f);
  withFile.volume.hints.valueRange = glm::vec2(-1024.0f, 3071.0f);
  withFile.render.compositing = Compositing::First;
  withFile.render.pointLight.reset();
  scenes.push_back(withFile);
  // Clipping (planes and a turned box) and a near cut.
  Scene clipped = unusualScene();
  clipped.render.clipPlanes = {ClipPlane{glm::vec3(0.3f, -1.0f / 3.0f, 0.9f), 0.07f},
                               ClipPlane{glm::vec3(0.0f, 0.0f, -2.0f), 1.0f / 7.0f}};
  clipped.render.clipBox = ClipBox{glm::vec3(-0.4f, -0.3f, -1.0f / 3.0f), glm::vec3(0.2f, 0.45f, 0.3f),
                                   glm::vec3(12.5f, -40.0f, 1.0f / 3.0f)};
  clipped.camera.nearCut = 0.3f;
  clipped.virtualScreen.camera.nearCut = 0.15f;
  scenes.push_back(clipped);
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const Scene& s = scenes[i];
    const std::string path = dir.file("scene" + std::to_string(i) + ".json");
    saveScene(path, s);
    const Scene loaded = loadScene(path);
    EXPECT_EQ(sceneToJson(loaded), sceneToJson(s)) << "scene " << i;
    // The loaded scene saves to the same bytes.
    const std::string again = dir.file("again" + std::to_string(i) + ".json");
    saveScene(again, loaded);
    std::ifstream a(path), b(again);
    const std::string textA((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>());
    const std::string textB((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
    EXPECT_EQ(textA, textB) << "scene " << i;
    // Every value came back exactly (not just its printed form).
    EXPECT_EQ(loaded.render.stepVoxels, s.render.stepVoxels);
    EXPECT_EQ(loaded.render.background, s.render.background);
    EXPECT_EQ(loaded.render.pointLight.has_value(), s.render.pointLight.has_value());
    EXPECT_EQ(loaded.camera.eye, s.camera.eye);
    EXPECT_EQ(loaded.camera.fovDegrees, s.camera.fovDegrees);
    EXPECT_EQ(loaded.transferFunction.table(), s.transferFunction.table());
    EXPECT_EQ(loaded.volume.source, s.volume.source);
    EXPECT_EQ(loaded.volume.hints.dims, s.volume.hints.dims);
    EXPECT_EQ(loaded.volume.hints.dtype, s.volume.hints.dtype);
    EXPECT_EQ(loaded.volume.hints.bigEndian, s.volume.hints.bigEndian);
    EXPECT_EQ(loaded.volume.hints.spacing, s.volume.hints.spacing);
    EXPECT_EQ(loaded.volume.hints.valueRange, s.volume.hints.valueRange);
    EXPECT_EQ(loaded.volume.builtinDims, s.volume.builtinDims);
    EXPECT_EQ(loaded.virtualScreen.width, s.virtualScreen.width);
    EXPECT_EQ(loaded.virtualScreen.screenDistance, s.virtualScreen.screenDistance);
    EXPECT_EQ(loaded.imageSize, s.imageSize);
    EXPECT_EQ(loaded.camera.nearCut, s.camera.nearCut);
    EXPECT_EQ(loaded.virtualScreen.camera.nearCut, s.virtualScreen.camera.nearCut);
    ASSERT_EQ(loaded.render.clipPlanes.size(), s.render.clipPlanes.size());
    for (std::size_t k = 0; k < s.render.clipPlanes.size(); ++k) {
      EXPECT_EQ(loaded.render.clipPlanes[k].normal, s.render.clipPlanes[k].normal);
      EXPECT_EQ(loaded.render.clipPlanes[k].offset, s.render.clipPlanes[k].offset);
    }
    ASSERT_EQ(loaded.render.clipBox.has_value(), s.render.clipBox.has_value());
    if (s.render.clipBox) {
      EXPECT_EQ(loaded.render.clipBox->min, s.render.clipBox->min);
      EXPECT_EQ(loaded.render.clipBox->max, s.render.clipBox->max);
      EXPECT_EQ(loaded.render.clipBox->rotationDegrees, s.render.clipBox->rotationDegrees);
    }
    // The same image, bit for bit (the volume stands in for the scene's source).
    Scene small = s;
    Scene smallLoaded = loaded;
    small.imageSize = smallLoaded.imageSize = glm::ivec2(24, 17);
    const ImageError err = compareImages(renderScene(smallLoaded, v), renderScene(small, v));
    EXPECT_EQ(err.maxAbs, 0.0) << "scene " << i;
  }
  // sceneFromJson(sceneToJson(s)) without a file.
  const Scene s = unusualScene();
  EXPECT_EQ(sceneToJson(sceneFromJson(sceneToJson(s), "memory")), sceneToJson(s));
}

// Loads `text` and returns the SceneError message (or fails the test).
std::string sceneError(const std::string& text) {
  try {
    (void)sceneFromJson(text, "bad-scene.json");
  } catch (const SceneError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a SceneError: " << e.what() << " for " << text;
    return e.what();
  }
  ADD_FAILURE() << "accepted " << text;
  return "";
}

// The JSON of a full scene with `value` placed at dotted `field` (created when missing).
std::string withField(const std::string& field, const json& value) {
  const Scene defaults;
  json j = json::parse(sceneToJson(defaults));
  json* node = &j;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = field.find('.', start);
    const std::string key = field.substr(start, dot - start);
    if (dot == std::string::npos) {
      (*node)[key] = value;
      break;
    }
    node = &(*node)[key];
    start = dot + 1;
  }
  return j.dump();
}

TEST(Scene, UnknownFieldsAtEveryLevelAreNamed) {
  const char* fields[] = {"colour",
                          "volume.colour",
                          "render.colour",
                          "camera.colour",
                          "image.colour",
                          "model.colour",
                          "virtual_screen.colour",
                          "virtual_screen.camera.colour",
                          "transfer_function.colour",
                          "clip.colour",
                          "clip.box.colour"};
  for (const char* field : fields) {
    const std::string message = sceneError(withField(field, 1));
    EXPECT_NE(message.find(field), std::string::npos) << field << " -> " << message;
    EXPECT_NE(message.find("bad-scene.json"), std::string::npos) << message;
  }
  // The documented misspelling trap: "steps" is not "step".
  const std::string message = sceneError(R"({"render": {"steps": 0.5}})");
  EXPECT_NE(message.find("render.steps"), std::string::npos) << message;
}

TEST(Scene, WrongTypesAreNamed) {
  struct Case {
    std::string field;
    json value;
  };
  const std::vector<Case> cases = {
      {"version", "1"},
      {"volume.source", 5},
      {"volume.dims", json::array({1, 2, "3"})},
      {"volume.dims", json::array({1, 2})},
      {"volume.dtype", true},
      {"volume.spacing", "1,1,1"},
      {"render.compositing", 3},
      {"render.step", "fast"},
      {"render.step", json::array({1})},
      {"render.early_termination", 1},
      {"render.cutoff", "high"},
      {"render.iso", nullptr},  // null is a wrong type too, not "absent"
      {"render.lighting", "on"},
      {"render.opacity_correction", 0},
      {"render.background", json::array({1, 2})},
      {"render.background", json::array({1, "2", 3})},
      {"render.shininess", json::object()},
      {"render.point_light", 2},
      {"render.max_segments", 1.5},
      {"camera.eye", "x"},
      {"camera.fov", json::array({30})},
      {"image.width", "512"},
      {"image.height", 1.5},
      {"model.scale", true},
      {"model.translate", json::array({0, 0, 0, 0})},
      {"virtual_screen.width", 2.5},
      {"virtual_screen.distance", "far"},
      {"virtual_screen.camera.up", json::array({0, 1})},
      {"render", json::array()},
      {"camera", 3},
      {"camera.near", "far"},
      {"clip", json::array()},
      {"clip.planes", json::object()},
      {"clip.planes", json::array({json::array({0, 0, 1})})},
      {"clip.planes", json::array({json::array({0, 0, 1, "0"})})},
      {"clip.box", 1},
      {"clip.box.min", json::array({0, 0})},
      {"clip.box.rotate_degrees", "none"},
  };
  for (const Case& c : cases) {
    const std::string text = withField(c.field, c.value);
    const std::string message = sceneError(text);
    EXPECT_NE(message.find(c.field), std::string::npos) << c.field << " = " << c.value.dump() << " -> " << message;
  }
  // Transfer-function points name the point.
  const std::string points = sceneError(R"({"transfer_function": {"points": [[0, 0, 0, 0, 0], [1, 1, 1]]}})");
  EXPECT_NE(points.find("points[1]"), std::string::npos) << points;
  EXPECT_NE(sceneError(R"({"transfer_function": {"preset": 3}})").find("transfer_function.preset"), std::string::npos);
  // Bad values (right type): named too.
  EXPECT_NE(sceneError(R"({"render": {"compositing": "foo"}})").find("render.compositing"), std::string::npos);
  EXPECT_NE(sceneError(R"({"volume": {"dtype": "int64"}})").find("volume.dtype"), std::string::npos);
  EXPECT_NE(sceneError(R"({"render": {"step": -1}})").find("step"), std::string::npos);
  EXPECT_NE(sceneError(R"({"render": {"cutoff": 1.5}})").find("cutoff"), std::string::npos);
  EXPECT_NE(sceneError(R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, 0]}})").find("camera"), std::string::npos);
  EXPECT_NE(sceneError(R"({"camera": {"eye": [0, 2, 0], "up": [0, 1, 0]}})").find("parallel"), std::string::npos);
  EXPECT_NE(
      sceneError(R"({"transfer_function": {"preset": "bucky", "points": [[0, 0, 0, 0, 0]]}})").find("exactly one"),
      std::string::npos);
  EXPECT_NE(sceneError("{\"render\": ").find("not valid JSON"), std::string::npos);
  // Clipping: hostile values name the field and say what is wrong.
  EXPECT_NE(sceneError(R"({"clip": {"planes": [[0, 0, 0, 1]]}})").find("clip.planes[0]' has a zero normal"),
            std::string::npos);
  EXPECT_NE(sceneError(R"({"clip": {"planes": [[0, 0, 1, 2e6]]}})").find("clip.planes[0]"), std::string::npos);
  EXPECT_NE(
      sceneError(R"({"clip": {"planes": [[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0],[1,0,0,0]]}})")
          .find("at most 6"),
      std::string::npos);
  EXPECT_NE(sceneError(R"({"clip": {"box": {"min": [0.1, 0, 0], "max": [0, 1, 1]}}})").find("clip.box.max"),
            std::string::npos);
  EXPECT_NE(sceneError(R"({"clip": {"box": {"min": [0, 0, 0]}}})").find("needs both"), std::string::npos);
  EXPECT_NE(sceneError(R"({"camera": {"near": -0.5}})").find("camera.near"), std::string::npos);
  EXPECT_NE(sceneError("[]").find("bad-scene.json"), std::string::npos);
}

TEST(Scene, RelativePathsResolveAgainstTheSceneFolder) {
  test::ScratchDir dir;
  const std::filesystem::path folder = dir.path() / "scenes" / "deep";
  std::filesystem::create_directories(folder / "tfs");
  // A TF file beside the scene, referenced relatively: it must load whatever the working directory.
  {
    std::ofstream tf(folder / "tfs" / "ramp.json");
    tf << R"({"points": [[0, 0, 0, 0, 0], [1, 1, 0.5, 0.25, 0.75]]})";
  }
  struct Case {
    std::string source, expected;
  };
  const std::string absolute = (dir.path() / "elsewhere" / "v.raw").string();
  const Case cases[] = {{"vols/a_8x8x8.raw", (folder / "vols" / "a_8x8x8.raw").lexically_normal().string()},
                        {"../b.nrrd", (dir.path() / "scenes" / "b.nrrd").lexically_normal().string()},
                        {"./c.nii.gz", (folder / "c.nii.gz").lexically_normal().string()},
                        {absolute, absolute},
                        {"builtin:shells", "builtin:shells"}};
  for (const Case& c : cases) {
    const std::string path = (folder / "scene.json").string();
    {
      std::ofstream out(path);
      out << json{{"volume", {{"source", c.source}}}, {"transfer_function", {{"file", "tfs/ramp.json"}}}}.dump();
    }
    const Scene s = loadScene(path);
    EXPECT_EQ(s.volume.source, c.expected) << c.source;
    EXPECT_EQ(s.transferFunction.evaluate(1.0f), glm::vec4(1.0f, 0.5f, 0.25f, 0.75f));
  }
  // From text with no base folder, a relative path stays as written.
  EXPECT_EQ(sceneFromJson(R"({"volume": {"source": "vols/a.raw"}})", "text").volume.source, "vols/a.raw");
  EXPECT_EQ(sceneFromJson(R"({"volume": {"source": "vols/a.raw"}})", "text", "/data/scenes").volume.source,
            "/data/scenes/vols/a.raw");
  // A missing TF file names the resolved path.
  const std::string path = (folder / "missing.json").string();
  {
    std::ofstream out(path);
    out << R"({"transfer_function": {"file": "tfs/none.json"}})";
  }
  try {
    (void)loadScene(path);
    ADD_FAILURE() << "loaded a scene with a missing TF file";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find((folder / "tfs" / "none.json").string()), std::string::npos) << e.what();
  }
  // A missing scene file names itself.
  try {
    (void)loadScene((folder / "nope.json").string());
    ADD_FAILURE() << "loaded a missing scene";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vvrt
