// ctest-labels: unit gl
// The engine's GL foundation on an OSMesa (llvmpipe) context: the context itself, a render
// target cleared and read back exactly, a full-screen triangle with a uniform colour, and the
// failure paths (a shader that does not compile keeps the previous program; GL errors are
// logged with the call and file:line).
#include <gtest/gtest.h>

#include <glad/gl.h>

#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/engine/gl/gl_check.h"
#include "vvrt/engine/gl/gl_context.h"
#include "vvrt/engine/gl/gl_log.h"
#include "vvrt/engine/gl/osmesa_context.h"
#include "vvrt/engine/gl/shader.h"
#include "vvrt/tests/support/lsan_mesa.h"

namespace vvrt::gl {
namespace {

// Exact in 8 bits: k/255 converts back to k (GL's float -> unorm8 rounds to nearest).
constexpr std::uint8_t kRed = 51, kGreen = 102, kBlue = 204;
glm::vec4 unorm(int r, int g, int b, int a = 255) { return glm::vec4(float(r), float(g), float(b), float(a)) / 255.0f; }

// A triangle covering the viewport from gl_VertexID alone (no vertex buffer; core profile
// still needs a vertex array bound).
constexpr const char* kFullScreenVertex = R"(
out vec2 vUv;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  vUv = p;
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";
constexpr const char* kUniformColourFragment = R"(
uniform vec4 uColour;
out vec4 fragColour;
void main() { fragColour = uColour; }
)";

ShaderStageSource stage(std::string part) { return {"#version 330 core", {std::move(part)}}; }

// Counts pixels of an RGB8 image that differ from (r, g, b).
std::size_t countOther(const std::vector<std::uint8_t>& rgb, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    n += (rgb[i] != r || rgb[i + 1] != g || rgb[i + 2] != b) ? 1 : 0;
  }
  return n;
}

class OsMesa : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    context_ = createContext(ContextKind::OSMesa, {64, 48}, "test", error);
    ASSERT_NE(context_, nullptr) << error;
    glGenVertexArrays(1, &vao_);
  }
  void TearDown() override {
    if (context_) glDeleteVertexArrays(1, &vao_);
  }
  void drawFullScreenTriangle() {
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
  }

  std::unique_ptr<GlContext> context_;
  GLuint vao_ = 0;
};

TEST_F(OsMesa, CreatesCoreContextOfAtLeast33) {
  const GlInfo& info = context_->info();
  std::cout << "OSMesa GL: " << info.toString() << "\n";
  EXPECT_EQ(context_->kindName(), "osmesa");
  EXPECT_TRUE(info.coreProfile) << info.toString();
  EXPECT_GE(info.major * 10 + info.minor, 33) << info.toString();
  EXPECT_FALSE(info.renderer.empty());
  // Debian's OSMesa is gallium llvmpipe unless GALLIUM_DRIVER says otherwise.
  if (info.renderer.find("llvmpipe") == std::string::npos) {
    std::cout << "note: renderer is not llvmpipe: " << info.renderer << "\n";
  }
  EXPECT_EQ(context_->framebufferSize(), glm::ivec2(64, 48));
  EXPECT_TRUE(context_->makeCurrent());
  EXPECT_FALSE(context_->shouldClose());
}

TEST_F(OsMesa, DefaultFramebufferReadsBackTopRowFirst) {
  auto* osmesa = dynamic_cast<OsMesaContext*>(context_.get());
  ASSERT_NE(osmesa, nullptr);
  // Whole buffer blue, then the top 10 rows red (GL's y = 0 is the bottom row).
  glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 48 - 10, 64, 10);
  glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  const std::vector<std::uint8_t> rgba = osmesa->readPixels();
  ASSERT_EQ(rgba.size(), 64u * 48u * 4u);
  const auto pixel = [&](int x, int y) { return &rgba[(std::size_t(y) * 64 + std::size_t(x)) * 4]; };
  EXPECT_EQ(pixel(5, 0)[0], 255);
  EXPECT_EQ(pixel(5, 0)[2], 0);
  EXPECT_EQ(pixel(5, 9)[0], 255);
  EXPECT_EQ(pixel(5, 10)[0], 0);
  EXPECT_EQ(pixel(5, 47)[2], 255);

  ASSERT_TRUE(osmesa->resize({20, 10}));
  EXPECT_EQ(osmesa->framebufferSize(), glm::ivec2(20, 10));
  EXPECT_EQ(osmesa->readPixels().size(), 20u * 10u * 4u);
}

TEST_F(OsMesa, FramebufferClearsToColourAndReadsBackExactly) {
  for (DepthFormat depth : {DepthFormat::Depth24, DepthFormat::Depth32F}) {
    // Odd width: RGB rows of 111 bytes exercise the pack alignment.
    Framebuffer target({37, 23}, depth);
    ASSERT_TRUE(target.ready()) << target.error();
    ASSERT_TRUE(target.bind());
    glClearColor(kRed / 255.0f, kGreen / 255.0f, kBlue / 255.0f, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    std::vector<std::uint8_t> rgb = target.readPixelsRgb8();
    ASSERT_EQ(rgb.size(), 37u * 23u * 3u);
    EXPECT_EQ(countOther(rgb, kRed, kGreen, kBlue), 0u);

    // Top rows first: paint GL's top 3 rows black and find them at the start.
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, 23 - 3, 37, 3);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    rgb = target.readPixelsRgb8();
    const std::vector<std::uint8_t> top(rgb.begin(), rgb.begin() + 37 * 3 * 3);
    const std::vector<std::uint8_t> rest(rgb.begin() + 37 * 3 * 3, rgb.end());
    EXPECT_EQ(countOther(top, 0, 0, 0), 0u);
    EXPECT_EQ(countOther(rest, kRed, kGreen, kBlue), 0u);

    ASSERT_TRUE(target.resize({8, 5}));
    EXPECT_EQ(target.size(), glm::ivec2(8, 5));
    EXPECT_EQ(target.readPixelsRgb8().size(), 8u * 5u * 3u);
    Framebuffer::bindDefault();
  }
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

TEST_F(OsMesa, FramebufferOfImpossibleSizeFailsWithMessage) {
  LogCapture capture;
  Framebuffer target({0, 10});
  EXPECT_EQ(target.state(), TargetState::Failed);
  EXPECT_NE(target.error().find("0 x 10"), std::string::npos) << target.error();
  EXPECT_FALSE(target.bind());
  EXPECT_TRUE(target.readPixelsRgb8().empty());
  EXPECT_TRUE(capture.contains("framebuffer size", LogLevel::Error)) << capture.text();
}

TEST_F(OsMesa, FullScreenTriangleDrawsUniformColour) {
  ShaderProgram program("uniform colour");
  ASSERT_TRUE(program.build(stage(kFullScreenVertex), stage(kUniformColourFragment))) << program.lastError();
  EXPECT_EQ(program.state(), ProgramState::Ready);

  Framebuffer target({40, 30});
  ASSERT_TRUE(target.bind());
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  ASSERT_TRUE(program.use());
  program.setUniform("uColour", unorm(kRed, kGreen, kBlue));
  drawFullScreenTriangle();
  EXPECT_EQ(countOther(target.readPixelsRgb8(), kRed, kGreen, kBlue), 0u);

  // A second colour through the cached location.
  program.setUniform("uColour", unorm(10, 20, 30));
  drawFullScreenTriangle();
  EXPECT_EQ(countOther(target.readPixelsRgb8(), 10, 20, 30), 0u);
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

TEST_F(OsMesa, SourcePartsFollowTheVersionLine) {
  // The fragment stage in three parts: declarations, a helper, main.
  ShaderStageSource fragment{
      "#version 330 core",
      {"uniform vec4 uColour;\nout vec4 fragColour;", "vec4 halve(vec4 c) { return vec4(c.rgb * 0.5, c.a); }",
       "void main() { fragColour = halve(uColour); }"}};
  ShaderProgram program("parts");
  ASSERT_TRUE(program.build(stage(kFullScreenVertex), fragment)) << program.lastError();
  Framebuffer target({8, 8});
  ASSERT_TRUE(target.bind());
  program.use();
  program.setUniform("uColour", unorm(200, 100, 50));
  drawFullScreenTriangle();
  EXPECT_EQ(countOther(target.readPixelsRgb8(), 100, 50, 25), 0u);

  // An error in part 2 is reported against source string 2.
  fragment.parts[1] = "vec4 halve(vec4 c) { return c * undefinedThing; }";
  LogCapture capture;
  EXPECT_FALSE(program.build(stage(kFullScreenVertex), fragment));
  std::cout << "Compile error as logged:\n" << capture.text();
  EXPECT_NE(program.lastError().find("2:1"), std::string::npos) << program.lastError();
}

TEST_F(OsMesa, FailedCompileKeepsPreviousProgramAndLogsItsName) {
  ShaderProgram program("tinted background");
  ASSERT_TRUE(program.build(stage(kFullScreenVertex), stage(kUniformColourFragment)));
  const unsigned int good = program.id();
  program.setUniform("uColour", unorm(kRed, kGreen, kBlue));

  LogCapture capture;
  EXPECT_FALSE(
      program.build(stage(kFullScreenVertex), stage("out vec4 fragColour;\nvoid main() { fragColour = oops; }")));
  EXPECT_EQ(program.state(), ProgramState::FailedKeptPrevious);
  EXPECT_EQ(program.id(), good);
  EXPECT_TRUE(capture.contains("'tinted background' (fragment): compile failed", LogLevel::Error)) << capture.text();
  EXPECT_TRUE(capture.contains("oops", LogLevel::Error)) << capture.text();  // the info log
  EXPECT_NE(program.lastError().find("compile failed"), std::string::npos);

  // The previous program still draws, uniforms included.
  ASSERT_TRUE(program.use());
  GLint current = 0;
  glGetIntegerv(GL_CURRENT_PROGRAM, &current);
  EXPECT_EQ(GLuint(current), good);
  Framebuffer target({16, 16});
  ASSERT_TRUE(target.bind());
  drawFullScreenTriangle();
  EXPECT_EQ(countOther(target.readPixelsRgb8(), kRed, kGreen, kBlue), 0u);

  // A later good build replaces it and clears the error.
  ASSERT_TRUE(program.build(stage(kFullScreenVertex), stage(kUniformColourFragment)));
  EXPECT_EQ(program.state(), ProgramState::Ready);
  EXPECT_TRUE(program.lastError().empty());
}

TEST_F(OsMesa, FirstBuildThatFailsToLinkIsFailedAndUseBindsNothing) {
  ShaderProgram program("mismatched varyings");
  LogCapture capture;
  // Each stage compiles, but the vertex stage writes vUv as a vec2 and this one reads a vec3.
  EXPECT_FALSE(program.build(stage(kFullScreenVertex), stage("in vec3 vUv;\nout vec4 fragColour;\n"
                                                             "void main() { fragColour = vec4(vUv, 1.0); }")));
  EXPECT_EQ(program.state(), ProgramState::Failed);
  EXPECT_FALSE(program.usable());
  EXPECT_TRUE(capture.contains("program 'mismatched varyings': link failed", LogLevel::Error)) << capture.text();
  EXPECT_FALSE(program.use());
  program.setUniform("uColour", glm::vec4(1.0f));  // a no-op, not a crash
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

TEST_F(OsMesa, UnknownUniformWarnsOnce) {
  ShaderProgram program("warn once");
  ASSERT_TRUE(program.build(stage(kFullScreenVertex), stage(kUniformColourFragment)));
  LogCapture capture;
  program.setUniform("uMissing", 1.0f);
  program.setUniform("uMissing", 2.0f);
  EXPECT_EQ(capture.count(LogLevel::Warning), 1u) << capture.text();
  EXPECT_EQ(program.uniformLocation("uMissing"), -1);
  EXPECT_GE(program.uniformLocation("uColour"), 0);
}

// A uniform the source declares but the compiler removed (a variant that does not use it) is
// normal for the raycaster's per-method programs: a debug line, not a warning.
TEST_F(OsMesa, ACompiledOutUniformIsADebugLineNotAWarning) {
  ShaderProgram program("compiled out");
  ASSERT_TRUE(
      program.build(stage(kFullScreenVertex), stage(std::string("uniform float uUnused;\n") + kUniformColourFragment)));
  LogCapture capture;
  program.setUniform("uUnused", 1.0f);
  EXPECT_EQ(capture.count(LogLevel::Warning), 0u) << capture.text();
  EXPECT_TRUE(capture.contains("'uUnused' (compiled out)", LogLevel::Debug)) << capture.text();
  EXPECT_EQ(program.uniformLocation("uUnused"), -1);
}

TEST_F(OsMesa, CheckedCallNamesCallErrorAndLocation) {
  LogCapture capture;
  const bool clean = VVRT_GL_CHECK(glEnable(0xDEAD));
  EXPECT_FALSE(clean);
  EXPECT_TRUE(capture.contains("GL_INVALID_ENUM after glEnable(0xDEAD) at ", LogLevel::Error)) << capture.text();
  EXPECT_TRUE(capture.contains("test_gl_context.cpp:", LogLevel::Error)) << capture.text();
  // The same error also came through KHR_debug, inside the call.
  if (context_->info().debugOutput) {
    EXPECT_TRUE(capture.contains("GL debug (api, error", LogLevel::Error)) << capture.text();
  }
  EXPECT_TRUE(VVRT_GL_CHECK(glDisable(GL_BLEND)));
  const GLboolean blend = VVRT_GL_CHECK_VALUE(glIsEnabled(GL_BLEND));
  EXPECT_EQ(blend, GLboolean(GL_FALSE));
}

TEST(OsMesaContexts, TwoContextsEachKeepTheirOwnState) {
  // glad's pointers are global; switching contexts must reload them and keep state apart.
  std::string error;
  auto first = createContext(ContextKind::OSMesa, {4, 4}, "first", error);
  ASSERT_NE(first, nullptr) << error;
  glClearColor(1, 0, 0, 1);
  auto second = createContext(ContextKind::OSMesa, {4, 4}, "second", error);
  ASSERT_NE(second, nullptr) << error;
  glClearColor(0, 1, 0, 1);
  ASSERT_TRUE(first->makeCurrent());
  glClear(GL_COLOR_BUFFER_BIT);
  const auto pixels = dynamic_cast<OsMesaContext&>(*first).readPixels();
  EXPECT_EQ(pixels[0], 255);
  EXPECT_EQ(pixels[1], 0);
  second.reset();
  ASSERT_TRUE(first->makeCurrent());
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

TEST(OsMesaContexts, BadSizeIsAnErrorValue) {
  std::string error;
  EXPECT_EQ(createContext(ContextKind::OSMesa, {0, 4}, "bad", error), nullptr);
  EXPECT_NE(error.find("size"), std::string::npos) << error;
}

}  // namespace
}  // namespace vvrt::gl
