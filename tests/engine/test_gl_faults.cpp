// ctest-labels: gl window hostile
// GL faults while rendering, headless and in the window, each leaving a message rather than a
// blank image, a crash or a dead window:
// - a volume one voxel past GL_MAX_3D_TEXTURE_SIZE along one axis (2049 on llvmpipe; cheap as
//   2049x2x2): `render --backend gl`'s path fails naming the limit; at the limit it renders;
// - GL_OUT_OF_MEMORY after the volume's glTexImage3D: injected (gl::injectGlErrorForTesting),
//   because llvmpipe cannot be made to run out of memory safely; the message names it;
// - a raycasting shader that does not compile (VVRT_SHADER_DIR with a broken volume_pass.frag):
//   headless, an error; in the window, the scene without the live raycast and one message;
// - a lost GL context: llvmpipe never resets, so the reset is simulated at the one place the
//   engine asks (gl::contextResetStatus, i.e. glGetGraphicsResetStatus); the window is made
//   again and the frame after it equals a run that had no reset. What is not simulated: GL
//   calls really failing in the lost context between the reset and its detection.
#include <gtest/gtest.h>

#include <glad/gl.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/engine/gl/gl_check.h"
#include "vvrt/engine/gl/gl_context.h"
#include "vvrt/engine/render/headless.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/scene.h"
#include "vvrt/tests/support/background_pixels.h"
#include "vvrt/tests/support/display_test.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/scoped_env.h"

namespace vvrt::engine {
namespace {

namespace fs = std::filesystem;

fs::path tempPath(const std::string& name) {
  return fs::temp_directory_path() / ("vvrt-glfaults-" + std::to_string(getpid()) + "-" + name);
}

Scene sphereScene(glm::ivec2 size = glm::ivec2(48, 48)) {
  Scene scene;
  scene.volume.source = "builtin:sphere";
  scene.volume.builtinDims = glm::ivec3(16);
  scene.transferFunction = TransferFunction::preset("sphere");
  scene.imageSize = size;
  return scene;
}
Volume sphereVolume() { return makeBuiltinVolume("sphere", glm::ivec3(16)); }

// A folder holding a volume_pass.frag that cannot compile (the other stages stay embedded).
struct BrokenShaderDir {
  fs::path dir = tempPath("shaders");
  std::unique_ptr<test::ScopedEnv> env;
  BrokenShaderDir() {
    fs::create_directories(dir);
    std::ofstream(dir / "volume_pass.frag") << "void main() { this is not GLSL; }\n";
    env = std::make_unique<test::ScopedEnv>("VVRT_SHADER_DIR", dir.string());
  }
  ~BrokenShaderDir() { fs::remove_all(dir); }
};

// The message of renderVolumeHeadless's InputError, or "" when it rendered.
std::string headlessError(const Scene& scene, const Volume& volume) {
  try {
    (void)renderVolumeHeadless(scene, volume);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

int max3dTextureSize() {
  std::string error;
  auto context = gl::createContext(gl::ContextKind::OSMesa, glm::ivec2(8, 8), "limit", error);
  if (!context) return 0;
  GLint size = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &size);
  return size;
}

// A ramp along x, so every voxel of the long axis matters.
Volume ramp(int width) {
  Volume v(glm::ivec3(width, 2, 2), DType::UInt8, glm::vec3(1.0f));
  auto* p = v.as<std::uint8_t>();
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < width; ++x) p[(z * 2 + y) * width + x] = std::uint8_t(x * 255 / (width - 1));
  v.computeValueRange();
  v.computeHistogram();
  return v;
}

TEST(GlFaultsHeadless, AVolumeOneVoxelPastTheTextureLimitFailsNamingTheLimitAndOneAtTheLimitRenders) {
  const int limit = max3dTextureSize();
  ASSERT_GT(limit, 0) << "no OSMesa context";
  if (limit > 16384) GTEST_SKIP() << "GL_MAX_3D_TEXTURE_SIZE " << limit << ": the test volume would be large";
  Scene scene = sphereScene();
  scene.transferFunction = TransferFunction::preset("sphere");
  const std::string past = headlessError(scene, ramp(limit + 1));
  EXPECT_NE(past.find("GL_MAX_3D_TEXTURE_SIZE"), std::string::npos) << past;
  EXPECT_NE(past.find(std::to_string(limit)), std::string::npos) << past;
  EXPECT_NE(past.find(std::to_string(limit + 1) + "x2x2"), std::string::npos) << past;
  EXPECT_NE(past.find("--backend cpu"), std::string::npos) << past;
  const std::string at = headlessError(scene, ramp(limit));
  EXPECT_EQ(at, "") << "a volume at the limit must render";
}

TEST(GlFaultsHeadless, OutOfMemoryAfterTheVolumeUploadIsAMessageNotABlackFrame) {
  const Scene scene = sphereScene();
  const Volume volume = sphereVolume();
  gl::injectGlErrorForTesting(GL_OUT_OF_MEMORY);
  const std::string error = headlessError(scene, volume);
  EXPECT_NE(error.find("GL_OUT_OF_MEMORY"), std::string::npos) << error;
  EXPECT_NE(error.find("16x16x16"), std::string::npos) << error;
  EXPECT_NE(error.find("GPU memory"), std::string::npos) << error;
  // The fault was the one upload's: the next render goes through and shows the sphere.
  const GlImage image = renderVolumeHeadless(scene, volume);
  EXPECT_GT(test::nonBackgroundPixels(image.rgb), std::size_t(48 * 48 / 20));
}

TEST(GlFaultsHeadless, AShaderThatDoesNotCompileIsAnErrorNamingTheShader) {
  BrokenShaderDir broken;
  const std::string error = headlessError(sphereScene(), sphereVolume());
  EXPECT_NE(error.find("raycasting shader did not build"), std::string::npos) << error;
  EXPECT_NE(error.find("fragment"), std::string::npos) << "the stage is named: " << error;
}

// The window runs `frames` frames of the teaching scene; `hook` (an extension) sees each.
struct WindowRun {
  DesktopResult result;
  std::vector<std::uint8_t> screenshot;
};

class Hook final : public DesktopExtension {
 public:
  std::function<void(int frame)> onEndFrame;
  int attached = 0;
  void attach(DesktopContext&) override { ++attached; }
  void endFrame(DesktopContext& ctx) override {
    if (onEndFrame) onEndFrame(ctx.frame);
  }
};

class GlFaultsWindow : public test::DisplayTest {
 protected:
  WindowRun run(int frames, Hook* hook = nullptr) {
    const fs::path png = tempPath("window.png");
    fs::remove(png);
    DesktopOptions options;
    options.frames = frames;
    options.screenshot = png.string();
    options.windowSize = glm::ivec2(160, 120);
    options.animate = false;
    WindowRun r;
    std::vector<DesktopExtension*> extensions;
    if (hook) extensions.push_back(hook);
    r.result = runDesktop(sphereScene(), std::make_shared<const Volume>(sphereVolume()), options, extensions);
    if (fs::exists(png)) {
      int w = 0, h = 0;
      r.screenshot = readPngRgb8(png.string(), w, h);
      fs::remove(png);
    }
    return r;
  }
};

std::size_t differingPixels(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size()) return ~std::size_t(0);
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < a.size(); i += 3) {
    bool differs = false;
    for (std::size_t c = 0; c < 3; ++c) differs = differs || std::abs(int(a[i + c]) - int(b[i + c])) > 2;
    n += differs ? 1u : 0u;
  }
  return n;
}

std::size_t countContaining(const std::vector<std::string>& lines, const std::string& needle) {
  std::size_t n = 0;
  for (const std::string& l : lines) n += l.find(needle) != std::string::npos ? 1u : 0u;
  return n;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

TEST_F(GlFaultsWindow, AShaderThatDoesNotCompileLeavesTheWindowRunningWithoutTheLiveViewAndOneMessage) {
  const WindowRun normal = run(4);
  ASSERT_TRUE(normal.result.opened) << normal.result.error;
  EXPECT_TRUE(normal.result.messages.empty()) << joined(normal.result.messages);
  BrokenShaderDir broken;
  const WindowRun faulty = run(4);
  ASSERT_TRUE(faulty.result.opened) << faulty.result.error;
  EXPECT_EQ(faulty.result.framesRendered, 4);
  EXPECT_EQ(countContaining(faulty.result.messages, "the live view is off: the raycasting shader did not build"), 1u)
      << joined(faulty.result.messages);
  ASSERT_FALSE(faulty.screenshot.empty());
  // The teaching scene (box, rays, samples) is still there; the volume is not.
  EXPECT_GT(test::nonBackgroundPixels(faulty.screenshot), std::size_t(160 * 120 / 100)) << "a blank window";
  EXPECT_GT(differingPixels(normal.screenshot, faulty.screenshot), std::size_t(50)) << "the volume was drawn anyway";
}

TEST_F(GlFaultsWindow, OutOfMemoryForTheVolumeLeavesTheWindowRunningWithAMessage) {
  gl::injectGlErrorForTesting(GL_OUT_OF_MEMORY);
  const WindowRun faulty = run(3);
  ASSERT_TRUE(faulty.result.opened) << faulty.result.error;
  EXPECT_EQ(faulty.result.framesRendered, 3);
  EXPECT_EQ(countContaining(faulty.result.messages, "GL_OUT_OF_MEMORY"), 1u) << joined(faulty.result.messages);
  EXPECT_GT(test::nonBackgroundPixels(faulty.screenshot), std::size_t(160 * 120 / 100)) << "a blank window";
}

TEST_F(GlFaultsWindow, ALostContextIsReplacedAndTheSceneDrawnAgainAsBefore) {
  const WindowRun normal = run(6);
  ASSERT_TRUE(normal.result.opened) << normal.result.error;
  Hook hook;
  hook.onEndFrame = [](int frame) {
    if (frame == 2) gl::simulateContextResetForTesting(gl::ContextReset::Guilty);
  };
  const WindowRun reset = run(6, &hook);
  ASSERT_TRUE(reset.result.opened) << reset.result.error;
  EXPECT_EQ(reset.result.contextResets, 1);
  EXPECT_EQ(reset.result.framesRendered, 6) << "the frames after the reset ran in the new window";
  EXPECT_EQ(hook.attached, 2) << "the extensions were attached to the new window";
  EXPECT_EQ(countContaining(reset.result.messages, "GL context was lost (GL_GUILTY_CONTEXT_RESET"), 1u)
      << joined(reset.result.messages);
  EXPECT_EQ(reset.result.error, "");
  // The last frame (in the new context, everything uploaded again) is the frame of a run
  // without a reset.
  EXPECT_LT(differingPixels(normal.screenshot, reset.screenshot), std::size_t(10));
}

TEST_F(GlFaultsWindow, AContextThatKeepsBeingLostClosesTheWindowWithAMessageNotALoop) {
  Hook hook;
  hook.onEndFrame = [](int) { gl::simulateContextResetForTesting(gl::ContextReset::Unknown); };
  const WindowRun r = run(50, &hook);
  ASSERT_TRUE(r.result.opened) << r.result.error;
  EXPECT_EQ(r.result.contextResets, kMaxContextResets + 1);
  EXPECT_EQ(r.result.framesRendered, kMaxContextResets + 1);
  EXPECT_NE(r.result.error.find("kept being lost"), std::string::npos) << r.result.error;
  EXPECT_EQ(countContaining(r.result.messages, "closing the window"), 1u) << joined(r.result.messages);
}

}  // namespace
}  // namespace vvrt::engine
