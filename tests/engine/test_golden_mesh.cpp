// ctest-labels: golden gl
// Hybrid scenes with glTF meshes (RENDERING.md §4, §10): GL against CPU by §8. The meshes are
// glTF files written here and loaded through the same path as `--mesh` (mesh_asset.h), placed
// by a scene transform. Cases: a mesh crossing the volume (in front of it, inside it and out the
// other side; one textured, one without normals), the eye inside the volume with a mesh in
// front, every compositing method, lit and unlit, and both eyes of a stereo pair.
// The whole teaching scene (issue 14 item 4): the observer's view drawn by LiveScene and the
// FrameRenderer (what `vvrt render --view scene --backend gl` draws) against the CPU scene view
// (cpu_scene_view.h: Embree's shapes, the tracer), with the volume's preview, without it (the
// grey box), with a mesh, and a dense screen (haze); silhouette pixels (CpuSceneView::silhouette)
// are exempt from the max rule and counted.
//   mono:   GL = renderVolumeHeadless (what `vvrt render --backend gl --mesh` draws: the mesh
//           pass into a depth target, the volume pass over it); CPU = Embree's layer
//           (MeshScene::layer) + Tracer::render (what `--backend cpu --mesh` does).
//   stereo: GL = FrameRenderer, the live path of the window and the headset, per eye (meshes
//           drawn into its geometry target); CPU = each pixel's ray as the live raycaster forms
//           it from the eye's asymmetric frustum, Embree's hit, the tracer's march cut there.
// Exempt from the max rule: the knife-edge pixels of golden_harness.h (the CPU value moves by
// more than 1/255 when the camera moves by 1e-5), and silhouette pixels (§10: the ray passes
// within 1e-4 of a triangle edge on a silhouette, found by moving the ray 1e-4 sideways: the
// hit appears, vanishes, or jumps in depth). Both counts are printed per case.
#include <gtest/gtest.h>

#include <glad/gl.h>

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/engine/render/headless.h"
#include "vvrt/engine/scene/cpu_scene_view.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/camera_frame.h"
#include "vvrt/raycast/mesh_asset.h"
#include "vvrt/raycast/mesh_scene.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/tests/support/gltf_files.h"
#include "vvrt/tests/support/golden_harness.h"
#include "vvrt/tests/support/method_cases.h"

namespace vvrt::engine {
namespace {

using namespace golden;
namespace fs = std::filesystem;

constexpr float kSilhouetteOffset = 1e-4f;  // §10

// A blue fog filling the builtin sphere (radius 0.4): thin enough that the meshes inside show.
TransferFunction fogTf() {
  return TransferFunction({ControlPoint{0.0f, glm::vec4(0.0f)}, ControlPoint{0.5f, glm::vec4(0.2f, 0.4f, 1.0f, 0.05f)},
                           ControlPoint{1.0f, glm::vec4(0.2f, 0.4f, 1.0f, 0.05f)}});
}

std::vector<RenderSettings> allSettings() {
  RenderSettings base;
  base.isoValue = 0.5f;
  return test::everyMethodUnlitAndLit(base);
}

std::string settingsName(const RenderSettings& s) {
  return std::string(toString(s.compositing)) + (s.lighting ? "-lit" : "-unlit");
}

// The meshes of the crossing scene, as files loaded and placed as a scene places them:
//   a rod (a long box without normals: face normals) through the volume from front-left to back-right,
//   a textured UV sphere half inside the fog sphere, half out.
std::vector<MeshAsset> crossingMeshes() {
  const fs::path dir = vvrt::test::outputDir("engine") / "meshes";
  fs::create_directories(dir);
  test::GltfFile rod;
  test::GltfPrimitive bar = test::flatBox(glm::vec3(-0.9f, -0.045f, -0.045f), glm::vec3(0.9f, 0.045f, 0.045f));
  bar.baseColour = glm::vec4(0.95f, 0.55f, 0.2f, 1.0f);
  rod.meshes.push_back({bar});
  rod.nodes.push_back(test::GltfNode{0, {}, {}, {}, {}, {}});
  rod.writeGltf((dir / "rod.gltf").string());

  test::GltfFile ball;
  test::GltfPrimitive sphere = test::uvSphere(glm::vec3(0.0f), 0.16f, 48, 24);
  sphere.baseColour = glm::vec4(0.9f, 0.9f, 0.8f, 1.0f);
  sphere.texture = 0;
  ball.meshes.push_back({sphere});
  // A smooth 8×4 texture (stripes of colour): bilinear on both paths.
  test::GltfTextureImage stripes{8, 4, {}, 10497};
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 8; ++x) {
      stripes.rgba.insert(stripes.rgba.end(),
                          {std::uint8_t(120 + 16 * x), std::uint8_t(60 + 40 * y), std::uint8_t(200 - 20 * x), 255});
    }
  }
  ball.textures.push_back(stripes);
  // In a node hierarchy: the parent moves it, the child turns it.
  test::GltfNode parent, child;
  parent.translation = glm::vec3(0.22f, 0.12f, 0.3f);
  parent.children = {1};
  child.mesh = 0;
  child.rotation = glm::vec4(0.0f, std::sin(0.3f), 0.0f, std::cos(0.3f));
  ball.nodes = {parent, child};
  ball.sceneRoots = {0};
  ball.writeGlb((dir / "ball.glb").string());

  ModelTransform rodPlace;
  rodPlace.rotationDegrees = glm::vec3(10.0f, 35.0f, 20.0f);
  rodPlace.translation = glm::vec3(0.02f, -0.05f, 0.0f);
  std::vector<MeshAsset> out;
  out.push_back(placeMesh(loadMeshAsset((dir / "rod.gltf").string()), rodPlace, std::nullopt));
  out.push_back(placeMesh(loadMeshAsset((dir / "ball.glb").string()), ModelTransform{}, std::nullopt));
  return out;
}

// A plate in front of an eye inside Bucky (from test_golden_eye_inside's "offcentre" eye).
std::vector<MeshAsset> plateMeshes() {
  const fs::path dir = vvrt::test::outputDir("engine") / "meshes";
  fs::create_directories(dir);
  test::GltfFile plate;
  test::GltfPrimitive box = test::flatBox(glm::vec3(-0.12f, -0.5f, -0.02f), glm::vec3(0.12f, 0.08f, 0.02f));
  box.baseColour = glm::vec4(0.3f, 0.85f, 0.4f, 1.0f);
  plate.meshes.push_back({box});
  plate.nodes.push_back(test::GltfNode{0, {}, {}, {}, {}, {}});
  plate.writeGlb((dir / "plate.glb").string());
  ModelTransform place;
  place.translation = glm::vec3(0.12f, 0.0f, -0.05f);
  place.rotationDegrees = glm::vec3(0.0f, 25.0f, 0.0f);
  return {placeMesh(loadMeshAsset((dir / "plate.glb").string()), place, std::nullopt)};
}

Camera insideCamera() {
  Camera a;
  a.eye = glm::vec3(0.08f, 0.05f, 0.22f);
  a.target = glm::vec3(0.0f, 0.0f, -1.0f);
  a.fovDegrees = 60.0f;
  return a;
}

// ---- the CPU side -------------------------------------------------------------------------

// G as the GL path's colour buffer holds it (MeshLayer's rule).
glm::vec3 storedColour(glm::vec3 g) { return glm::floor(glm::clamp(g, 0.0f, 1.0f) * 255.0f + 0.5f) / 255.0f; }

// The camera's image as `vvrt render --backend cpu --mesh` makes it.
Image cpuMono(const Volume& volume, const TransferFunction& tf, const RenderSettings& s, const Camera& camera,
              const MeshScene& meshes) {
  const Tracer tracer(volume, tf, s);
  const MeshLayer layer = meshes.layer(camera, kSize, kSize, s, 1);
  ImageRenderOptions options;
  options.threads = 1;
  options.geometry = layer.view();
  return tracer.render(camera, kSize, kSize, options);
}

// One pixel's ray of a view as volume_pass.frag forms it (golden_harness.h's renderCpuView).
struct ViewRays {
  glm::vec3 eye, R, U, F;
  glm::vec2 tanScale, tanOffset;
  explicit ViewRays(const View& view) {
    const glm::dmat4 inverseView = glm::inverse(glm::dmat4(view.view));
    const glm::dmat4 P(view.projection);
    R = glm::vec3(glm::normalize(glm::dvec3(inverseView[0])));
    U = glm::vec3(glm::normalize(glm::dvec3(inverseView[1])));
    F = glm::vec3(-glm::normalize(glm::dvec3(inverseView[2])));
    tanScale = glm::vec2(float(1.0 / P[0][0]), float(1.0 / P[1][1]));
    tanOffset = glm::vec2(float(P[2][0] / P[0][0]), float(P[2][1] / P[1][1]));
    eye = view.eyePosition();
  }
  glm::vec3 direction(int px, int py) const {
    const int gy = kSize - 1 - py;
    const glm::vec2 ndc = (glm::vec2(float(px), float(gy)) + glm::vec2(0.5f)) / float(kSize) * 2.0f - glm::vec2(1.0f);
    return glm::normalize(R * (ndc.x * tanScale.x + tanOffset.x) + U * (ndc.y * tanScale.y + tanOffset.y) + F);
  }
};

Image cpuView(const Volume& volume, const TransferFunction& tf, const RenderSettings& s, const View& view,
              const MeshScene& meshes) {
  const Tracer tracer(volume, tf, s);
  const ViewRays rays(view);
  Image image(kSize, kSize);
  for (int py = 0; py < kSize; ++py) {
    for (int px = 0; px < kSize; ++px) {
      const glm::vec3 D = rays.direction(px, py);
      const MeshHit h = meshes.intersect(rays.eye, D, 0.0f);
      const float tg = h.hit ? h.t : std::numeric_limits<float>::infinity();
      const RayValue<float> v = tracer.cast(rays.eye, D, tg, NearCut{});
      const glm::vec3 G = h.hit ? storedColour(meshes.colourAt(h, rays.eye, D, s)) : s.background;
      image.pixels[std::size_t(py) * kSize + std::size_t(px)] = v.C + G * (1.0f - v.A);
    }
  }
  return image;
}

// §10's silhouette pixels: the ray moved 1e-4 sideways (either way along R and U) meets another
// mesh or none, or the same mesh at a depth far from its own (an occluding edge).
using RayOf = std::function<void(int px, int py, glm::vec3& origin, glm::vec3& direction, glm::vec3& R, glm::vec3& U)>;
std::vector<bool> silhouettePixels(const MeshScene& meshes, const RayOf& rayOf) {
  std::vector<bool> out(std::size_t(kSize) * kSize, false);
  for (int py = 0; py < kSize; ++py) {
    for (int px = 0; px < kSize; ++px) {
      glm::vec3 o, D, R, U;
      rayOf(px, py, o, D, R, U);
      const MeshHit h = meshes.intersect(o, D);
      bool edge = false;
      for (const glm::vec3 side : {R, -R, U, -U}) {
        const MeshHit m = meshes.intersect(o + side * kSilhouetteOffset, D);
        if (m.hit != h.hit || (h.hit && (m.mesh != h.mesh || std::abs(m.t - h.t) > 1e-2f))) edge = true;
      }
      out[std::size_t(py) * kSize + std::size_t(px)] = edge;
    }
  }
  return out;
}

struct Judged {
  Agreement a;
  std::size_t silhouette = 0;  // silhouette pixels among the exempt ones
};

Judged judge(const std::vector<std::uint8_t>& glImage, const Image& cpuFloat, const CpuRender& cpuOf,
             const RenderSettings& s, const Camera& camera, const std::vector<bool>& silhouette,
             const std::string& name) {
  const std::vector<std::uint8_t> cpu = toRgb8(cpuFloat);
  Judged j;
  if (glImage.size() != cpu.size()) {
    ADD_FAILURE() << name << ": GL image has " << glImage.size() << " bytes, CPU " << cpu.size();
    return j;
  }
  j.a = compare(glImage, cpu);
  if (j.a.over2 > 0) {
    std::vector<bool> exempt = knifeEdgePixelsOf(cpuOf, s, camera, cpuFloat);
    for (std::size_t i = 0; i < exempt.size(); ++i) {
      if (silhouette[i] && !exempt[i] && channelDelta(glImage, cpu, i) > 2) ++j.silhouette;
      exempt[i] = exempt[i] || silhouette[i];
    }
    j.a = compare(glImage, cpu, exempt);
  }
  std::cout << "  " << std::left << std::setw(34) << name << j.a.toString() << " (" << j.silhouette
            << " of them silhouette-only)\n";
  if (!j.a.passes()) std::cout << "    diff image: " << writeDiffImage(name, glImage, cpu, kSize, kSize) << "\n";
  return j;
}

std::size_t meshPixels(const MeshScene& meshes, const Camera& camera) {
  return meshes.layer(camera, kSize, kSize, RenderSettings{}, 1).hits;
}

// ---- mono: the CLI's two paths --------------------------------------------------------------

struct MonoCase {
  std::string name;
  std::string volume;
  TransferFunction tf;
  Camera camera;
  std::vector<MeshAsset> meshes;
};

void runMono(const MonoCase& c) {
  const Volume volume = makeBuiltinVolume(c.volume);
  const MeshScene meshes(c.meshes);
  const std::size_t covered = meshPixels(meshes, c.camera);
  std::cout << c.name << ": meshes (" << meshes.triangleCount() << " triangles) cover " << covered << " of "
            << kSize * kSize << " px\n";
  ASSERT_GT(covered, std::size_t(kSize * kSize / 20)) << "the meshes should cover a good part of the image";
  const std::vector<bool> silhouette =
      silhouettePixels(meshes, [&](int px, int py, glm::vec3& o, glm::vec3& D, glm::vec3& R, glm::vec3& U) {
        const CameraFrame frame(c.camera);
        o = c.camera.eye;
        D = frame.pixelDirection(float(px), float(py), kSize, kSize);
        R = frame.R;
        U = frame.U;
      });
  for (const RenderSettings& s : allSettings()) {
    const std::string name = c.name + "-" + settingsName(s);
    SCOPED_TRACE(name);
    Scene scene;
    scene.transferFunction = c.tf;
    scene.render = s;
    scene.camera = c.camera;
    scene.imageSize = glm::ivec2(kSize);
    HeadlessGeometry geometry;
    geometry.meshes = &c.meshes;
    const GlImage gl = renderVolumeHeadless(scene, volume, geometry);
    const CpuRender cpuOf = [&](const Camera& cam, const RenderSettings& rs) {
      return cpuMono(volume, c.tf, rs, cam, meshes);
    };
    const Judged j = judge(gl.rgb, cpuOf(c.camera, s), cpuOf, s, c.camera, silhouette, name);
    EXPECT_LE(j.a.maxDeltaNotExempt, 2) << j.a.toString();
    EXPECT_GE(j.a.fractionWithin1(), 0.999) << j.a.toString();
  }
}

TEST(GoldenMesh, MeshCrossingTheVolumeAgreesForEveryMethod) {
  runMono({"crossing", "sphere", fogTf(), goldenCamera(), crossingMeshes()});
}

TEST(GoldenMesh, EyeInsideTheVolumeWithAMeshInFrontAgrees) {
  runMono({"inside", "buckyball", TransferFunction::preset("bucky"), insideCamera(), plateMeshes()});
}

// The mesh stops the volume: with the rod in front of the fog, the pixels it covers show the rod
// (the fog behind it is gone), and a mesh hidden behind an opaque volume changes nothing.
TEST(GoldenMesh, TheVolumeStopsAtTheMesh) {
  const Volume volume = makeBuiltinVolume("sphere");
  const std::vector<MeshAsset> meshes = crossingMeshes();
  const MeshScene scene(meshes);
  const Camera camera = goldenCamera();
  const MeshLayer layer = scene.layer(camera, kSize, kSize, RenderSettings{}, 1);
  RenderSettings s;
  const Image with = cpuMono(volume, fogTf(), s, camera, scene);
  const Image without = Tracer(volume, fogTf(), s).render(camera, kSize, kSize);
  Scene sc;
  sc.transferFunction = fogTf();
  sc.render = s;
  sc.camera = camera;
  sc.imageSize = glm::ivec2(kSize);
  HeadlessGeometry g;
  g.meshes = &meshes;
  const GlImage gl = renderVolumeHeadless(sc, volume, g);
  writePngRgb8((vvrt::test::outputDir("engine") / "golden_mesh_crossing_gl.png").string(), kSize, kSize, gl.rgb);
  writePng((vvrt::test::outputDir("engine") / "golden_mesh_crossing_cpu.png").string(), with);
  double changed = 0;
  std::size_t hit = 0;
  for (std::size_t i = 0; i < layer.distance.size(); ++i) {
    if (!std::isfinite(layer.distance[i])) {
      EXPECT_EQ(with.pixels[i], without.pixels[i]) << "pixel " << i << " has no mesh yet changed";
      continue;
    }
    ++hit;
    changed += double(glm::length(with.pixels[i] - without.pixels[i]));
  }
  ASSERT_GT(hit, 100u);
  EXPECT_GT(changed / double(hit), 0.1) << "the meshes should show where they are";
}

// ---- stereo: the live frame path -------------------------------------------------------------

class GoldenMeshStereo : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    context_ = gl::createContext(gl::ContextKind::OSMesa, glm::ivec2(kSize), "mesh stereo", error);
    ASSERT_TRUE(context_) << error;
    context_->makeCurrent();
  }
  void TearDown() override {
    if (context_) context_->makeCurrent();
    context_.reset();
  }
  std::unique_ptr<gl::GlContext> context_;
};

TEST_F(GoldenMeshStereo, BothEyesOfTheLiveFrameAgree) {
  const Volume volume = makeBuiltinVolume("sphere");
  const TransferFunction tf = fogTf();
  const std::vector<MeshAsset> meshes = crossingMeshes();
  const MeshScene scene(meshes);
  const Camera camera = goldenCamera();
  const float separation = 0.064f, convergence = glm::length(camera.target - camera.eye);
  const auto eyeView = [&](const Camera& c, int eye) {
    return stereoViews(c.eye, c.target, c.up, c.fovDegrees, glm::ivec2(kSize), separation,
                       convergence)[std::size_t(eye)];
  };
  std::size_t eyesDiffer = 0;
  std::vector<std::uint8_t> firstEye;
  {
    FrameRenderer renderer;
    ASSERT_TRUE(renderer.meshes().program().usable()) << renderer.meshes().program().lastError();
    renderer.volume().setVolume(volume);
    renderer.volume().setTransferFunction(tf);
    renderer.volume().setNearCut(0.0f);  // rays from the eye, as on the CPU
    renderer.meshes().upload(meshes);
    gl::Framebuffer target(glm::ivec2(kSize), gl::DepthFormat::Depth24);
    ASSERT_TRUE(target.ready()) << target.error();
    for (const RenderSettings& s : {allSettings()[0], allSettings()[3], allSettings()[7]}) {
      renderer.volume().setSettings(s, {});
      renderer.meshes().setLighting(s);
      for (int eye = 0; eye < 2; ++eye) {
        const std::string name = std::string("stereo-") + (eye == 0 ? "left-" : "right-") + settingsName(s);
        SCOPED_TRACE(name);
        target.bind();
        glClearColor(s.background.x, s.background.y, s.background.z, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        FrameInput in;
        in.background = s.background;
        renderer.render({eyeView(camera, eye)}, RenderTarget{target.id(), glm::ivec2(kSize)}, in);
        glFinish();
        const std::vector<std::uint8_t> gl = target.readPixelsRgb8();
        if (eye == 0) firstEye = gl;
        else
          for (std::size_t i = 0; i < gl.size() / 3; ++i) eyesDiffer += channelDelta(gl, firstEye, i) > 8 ? 1 : 0;
        const View view = eyeView(camera, eye);
        const std::vector<bool> silhouette =
            silhouettePixels(scene, [&](int px, int py, glm::vec3& o, glm::vec3& D, glm::vec3& R, glm::vec3& U) {
              const ViewRays rays(view);
              o = rays.eye;
              D = rays.direction(px, py);
              R = rays.R;
              U = rays.U;
            });
        const CpuRender cpuOf = [&](const Camera& cam, const RenderSettings& rs) {
          return cpuView(volume, tf, rs, eyeView(cam, eye), scene);
        };
        const Judged j = judge(gl, cpuOf(camera, s), cpuOf, s, camera, silhouette, name);
        EXPECT_LE(j.a.maxDeltaNotExempt, 2) << j.a.toString();
        EXPECT_GE(j.a.fractionWithin1(), 0.999) << j.a.toString();
      }
    }
  }
  EXPECT_GT(eyesDiffer, 50u) << "the two eyes should see the meshes from different places";
}

// Props (mesh_pass.h: the headset's controllers, plinth and floor) go through the same mesh pass
// as the scene's meshes: an asset uploaded once in its file's space and placed by a model matrix
// each frame draws what the same asset placed as a scene mesh draws, the volume stopping at it
// alike (the scene-mesh path is the one held to the CPU above); the next frame's matrix moves it
// with no upload, and an instance's colour replaces the file's as a placement's does.
TEST_F(GoldenMeshStereo, APropPlacedEachFrameDrawsAsTheSameMeshPlacedInTheScene) {
  const Volume volume = makeBuiltinVolume("sphere");
  const TransferFunction tf = fogTf();
  (void)crossingMeshes();  // writes rod.gltf
  const MeshAsset rod = loadMeshAsset((vvrt::test::outputDir("engine") / "meshes" / "rod.gltf").string());
  ModelTransform first, second;
  first.rotationDegrees = glm::vec3(10.0f, 35.0f, 20.0f);
  first.translation = glm::vec3(0.02f, -0.05f, 0.0f);
  second.rotationDegrees = glm::vec3(-30.0f, 80.0f, 5.0f);
  second.translation = glm::vec3(0.05f, 0.1f, 0.1f);
  second.scale = 0.7f;
  const glm::vec3 green(0.2f, 0.9f, 0.3f);
  const Camera camera = goldenCamera();
  const View view = pinholeView(camera.eye, camera.target, camera.up, camera.fovDegrees, glm::ivec2(kSize));
  RenderSettings s;
  s.lighting = true;
  std::vector<std::uint8_t> sceneFirst, propFirst, sceneSecond, propSecond, volumeAlone;
  {
    FrameRenderer renderer;
    renderer.volume().setVolume(volume);
    renderer.volume().setTransferFunction(tf);
    renderer.volume().setNearCut(0.0f);
    renderer.volume().setSettings(s, {});
    renderer.meshes().setLighting(s);
    gl::Framebuffer target(glm::ivec2(kSize), gl::DepthFormat::Depth24);
    ASSERT_TRUE(target.ready()) << target.error();
    auto draw = [&]() {
      target.bind();
      glClearColor(s.background.x, s.background.y, s.background.z, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      FrameInput in;
      in.background = s.background;
      renderer.render({view}, RenderTarget{target.id(), glm::ivec2(kSize)}, in);
      glFinish();
      return target.readPixelsRgb8();
    };
    volumeAlone = draw();
    renderer.meshes().upload({placeMesh(rod, first, std::nullopt)});
    sceneFirst = draw();
    renderer.meshes().upload({placeMesh(rod, second, green)});
    sceneSecond = draw();
    renderer.meshes().upload({});
    ASSERT_EQ(renderer.meshes().addProp(rod), 0);
    renderer.meshes().setInstances({{0, first.matrix(), std::nullopt}});
    propFirst = draw();
    renderer.meshes().setInstances({{0, second.matrix(), glm::vec4(green, 1.0f)}});
    propSecond = draw();
  }
  const auto differing = [](const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int by) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size() / 3; ++i) n += channelDelta(a, b, i) > by ? 1 : 0;
    return n;
  };
  const std::size_t pixels = std::size_t(kSize) * kSize;
  // The rod shows (in and out of the fog) and moves between the frames.
  EXPECT_GT(differing(sceneFirst, volumeAlone, 8), pixels / 50);
  EXPECT_GT(differing(sceneFirst, sceneSecond, 8), pixels / 50);
  // The prop's frames equal the scene mesh's (the same triangles placed on the GPU instead of the
  // CPU: a rounding may move an edge pixel).
  const std::size_t a = differing(propFirst, sceneFirst, 1), b = differing(propSecond, sceneSecond, 1);
  std::cout << "  prop vs scene mesh: " << a << " and " << b << " of " << pixels << " pixels differ by > 1/255\n";
  EXPECT_LE(a, pixels / 500);
  EXPECT_LE(b, pixels / 500);
}

// Negative control: the live frame with depth compositing off (the volume drawn over the meshes,
// the peers' bug) must break the rule the tests above hold it to, where the rod is in the fog.
TEST_F(GoldenMeshStereo, IgnoringTheMeshDepthBreaksTheRule) {
  const Volume volume = makeBuiltinVolume("sphere");
  const TransferFunction tf = fogTf();
  const std::vector<MeshAsset> meshes = crossingMeshes();
  const MeshScene scene(meshes);
  const Camera camera = goldenCamera();
  const View view = pinholeView(camera.eye, camera.target, camera.up, camera.fovDegrees, glm::ivec2(kSize));
  const RenderSettings s;
  std::vector<std::uint8_t> on, off;
  {
    FrameRenderer renderer;
    renderer.volume().setVolume(volume);
    renderer.volume().setTransferFunction(tf);
    renderer.volume().setNearCut(0.0f);
    renderer.volume().setSettings(s, {});
    renderer.meshes().upload(meshes);
    renderer.meshes().setLighting(s);
    gl::Framebuffer target(glm::ivec2(kSize), gl::DepthFormat::Depth24);
    ASSERT_TRUE(target.ready()) << target.error();
    for (const bool depth : {true, false}) {
      target.bind();
      glClearColor(s.background.x, s.background.y, s.background.z, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      FrameInput in;
      in.depthCompositing = depth;
      renderer.render({view}, RenderTarget{target.id(), glm::ivec2(kSize)}, in);
      glFinish();
      (depth ? on : off) = target.readPixelsRgb8();
    }
  }
  const std::vector<std::uint8_t> cpu = toRgb8(cpuView(volume, tf, s, view, scene));
  const Agreement good = compare(on, cpu), bad = compare(off, cpu);
  std::cout << "  depth compositing on:  " << good.toString() << "\n  depth compositing off: " << bad.toString()
            << "\n";
  EXPECT_TRUE(good.passes()) << good.toString();
  EXPECT_FALSE(bad.passes()) << bad.toString();
  EXPECT_GT(bad.maxDelta, 30);
}

// ---- the whole teaching scene ----------------------------------------------------------------

struct SceneCase {
  std::string name;
  int screen = 3;       // virtual screen W = H
  bool preview = true;  // the volume's live raycast (off: the grey box)
  bool mesh = false;    // the rod through the volume
};

TEST(GoldenSceneView, CpuSceneViewAgreesWithGl) {
  GlHarness& h = GlHarness::get();
  if (!h.ready()) GTEST_SKIP() << "no OSMesa context: " << h.error();
  const glm::ivec2 size(160, 120);
  const std::vector<MeshAsset> meshesForFiles = crossingMeshes();  // writes rod.gltf and ball.glb
  const fs::path dir = vvrt::test::outputDir("engine") / "meshes";
  for (const SceneCase& c : {SceneCase{"default", 3, true, false}, SceneCase{"no-preview", 3, false, false},
                             SceneCase{"mesh", 4, true, true}, SceneCase{"dense-haze", 20, true, false}}) {
    SCOPED_TRACE(c.name);
    Scene scene;
    scene.volume.source = "builtin:sphere";
    scene.transferFunction = fogTf();
    scene.imageSize = size;
    scene.virtualScreen.width = scene.virtualScreen.height = c.screen;
    if (c.mesh) {
      MeshPlacement rod;
      rod.file = (dir / "rod.gltf").string();
      rod.transform.rotationDegrees = glm::vec3(10.0f, 35.0f, 20.0f);
      scene.meshes.push_back(rod);
    }
    const auto volume = std::make_shared<const Volume>(makeBuiltinVolume("sphere"));
    scene.camera = observerCameraFor(scene, *volume);
    TeachingSceneOptions options;
    options.showPreview = c.preview;

    std::vector<std::uint8_t> gl;
    {
      FrameRenderer renderer;
      renderer.volume().setNearCut(scene.camera.nearCut);
      LiveScene live(scene, volume);
      live.sceneOptions = options;
      live.animation.setSettings({false});
      gl::Framebuffer target(size, gl::DepthFormat::Depth24);
      ASSERT_TRUE(target.ready()) << target.error();
      const View view =
          pinholeView(scene.camera.eye, scene.camera.target, scene.camera.up, scene.camera.fovDegrees, size);
      live.prepare(renderer);
      live.draw(renderer, {view}, RenderTarget{target.id(), size}, live.frameInput(true));
      glFinish();
      gl = target.readPixelsRgb8();
    }
    CpuSceneViewOptions cpuOptions;
    cpuOptions.scene = options;
    cpuOptions.silhouettes = true;
    const CpuSceneView cpuView = renderSceneViewCpu(scene, volume, cpuOptions);
    const std::vector<std::uint8_t> cpu = toRgb8(cpuView.image);
    const Agreement a = compare(gl, cpu, cpuView.silhouette);
    // §8's 99.9 % rule over the pixels that are not silhouette pixels (a scene of lines and
    // 1-pixel rays is mostly outline: each is counted and printed).
    std::size_t kept = 0, keptWithin1 = 0;
    for (std::size_t i = 0; i < cpu.size() / 3; ++i) {
      if (cpuView.silhouette[i]) continue;
      ++kept;
      keptWithin1 += channelDelta(gl, cpu, i) <= 1 ? 1 : 0;
    }
    const double within1 = kept ? double(keptWithin1) / double(kept) : 0.0;
    // Only the silhouette pixels are exempt: every other pixel within 2/255 (§8's max rule).
    const bool passes = a.maxDeltaNotExempt <= 2 && within1 >= 0.999;
    std::cout << "  scene view " << c.name << ": " << a.toString() << "; " << cpuView.silhouettePixels
              << " silhouette px (" << std::fixed << std::setprecision(3) << 100.0 * within1
              << " % of the others within 1/255), " << cpuView.geometryPixels << " px with geometry, " << cpuView.shapes
              << " shapes\n";
    // Always written (GL | CPU | difference): what is left differs only on silhouettes.
    std::cout << "  diff: " << writeDiffImage("scene_" + c.name, gl, cpu, size.x, size.y) << "\n";
    if (!passes) {
      std::cout << "  not exempt:";
      for (std::size_t i = 0, shown = 0; i < cpu.size() / 3 && shown < 16; ++i) {
        if (channelDelta(gl, cpu, i) <= 2 || cpuView.silhouette[i]) continue;
        std::cout << " (" << i % std::size_t(size.x) << "," << i / std::size_t(size.x) << ")";
        ++shown;
      }
      std::cout << "\n";
    }
    EXPECT_LE(a.maxDeltaNotExempt, 2) << a.toString();
    EXPECT_GE(within1, 0.999) << a.toString();
    // Silhouettes are a minority where the volume hides the floor grid (its 1-pixel lines
    // 4 pixels apart make most of the floor outline where it shows).
    if (c.preview && c.screen < 16) {
      EXPECT_LT(cpuView.silhouettePixels, std::size_t(size.x * size.y / 4));
    }
    // The comparison sees the geometry: it covers a good part of the picture.
    EXPECT_GT(cpuView.geometryPixels, std::size_t(size.x * size.y / 50));
  }
}

}  // namespace
}  // namespace vvrt::engine
