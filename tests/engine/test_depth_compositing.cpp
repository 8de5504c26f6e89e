// ctest-labels: golden gl
// Hybrid scenes (RENDERING.md §4, §7): opaque geometry inside the volume cuts each ray at the
// geometry's distance, and its colour stands behind the volume. An analytic opaque sphere is
// given to both paths as the same per-pixel geometry: to the CPU tracer as ray distances, to the
// GL raycaster as colour + window depth (the distance turned into depth with the projection of
// pinholeView). The GL image must equal the CPU image by §8; with depth compositing off the image
// must be visibly wrong where the sphere is (the original's broken compositing, paper Fig. 12).
// Then the real frame path (GeometryPass + VolumePass in FrameRenderer): a sphere in front of a
// dense volume shows, one behind it is hidden.
#include <gtest/gtest.h>

#include <glad/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/engine/gl/gl_context.h"
#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/engine/render/geometry_pass.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/engine/render/volume_pass.h"
#include "vvrt/raycast/image.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/tests/support/lsan_mesa.h"
#include "vvrt/tests/support/method_cases.h"

namespace vvrt::engine {
namespace {

constexpr int kSize = 96;
constexpr float kInf = std::numeric_limits<float>::infinity();

Camera testCamera() {
  Camera c;
  c.eye = glm::vec3(1.6f, 1.1f, 1.9f);
  c.target = glm::vec3(0.0f);
  c.fovDegrees = 32.0f;
  return c;
}

// A blue fog filling the builtin sphere (density 1 inside radius 0.4): thin enough that the
// geometry inside it shows, thick enough that the fog behind the geometry matters.
TransferFunction fogTf() {
  return TransferFunction({ControlPoint{0.0f, glm::vec4(0.0f)}, ControlPoint{0.5f, glm::vec4(0.2f, 0.4f, 1.0f, 0.04f)},
                           ControlPoint{1.0f, glm::vec4(0.2f, 0.4f, 1.0f, 0.04f)}});
}

// The opaque analytic sphere, per pixel of the camera's image (row 0 at the top).
struct SphereGeometry {
  std::vector<float> distance;     // along the pixel's ray, +inf: none (CPU)
  std::vector<glm::vec3> colour;   // byte/255, so both paths see the same colour
  std::vector<std::uint8_t> rgb8;  // GL colour texture
  std::vector<float> depth;        // GL window depth in [0,1], 1: none
  std::size_t pixels = 0;          // pixels the sphere covers
};

const glm::vec3 kSphereCentre(0.04f, -0.03f, 0.02f);
constexpr float kSphereRadius = 0.15f;

SphereGeometry analyticSphere(const Camera& camera) {
  SphereGeometry g;
  const std::size_t n = std::size_t(kSize) * std::size_t(kSize);
  g.distance.assign(n, kInf);
  g.colour.assign(n, glm::vec3(0.0f));
  g.rgb8.assign(3 * n, 0);
  g.depth.assign(n, 1.0f);
  // The same projection the GL path gets (pinholeView), so depth = (ndc_z + 1)/2 of the point.
  const View view = pinholeView(camera.eye, camera.target, camera.up, camera.fovDegrees, glm::ivec2(kSize));
  const glm::dmat4 viewProjection = glm::dmat4(view.projection) * glm::dmat4(view.view);
  for (int py = 0; py < kSize; ++py) {
    for (int px = 0; px < kSize; ++px) {
      glm::vec3 o, d;
      Tracer::pixelRay(camera, kSize, kSize, px, py, o, d);
      // |o + t·d − c|² = r², in double; the nearer root.
      const glm::dvec3 oc = glm::dvec3(o) - glm::dvec3(kSphereCentre);
      const double b = glm::dot(oc, glm::dvec3(d));
      const double disc = b * b - (glm::dot(oc, oc) - double(kSphereRadius) * kSphereRadius);
      if (disc < 0) continue;
      const double t = -b - std::sqrt(disc);
      const std::size_t i = std::size_t(py) * std::size_t(kSize) + std::size_t(px);
      const glm::dvec3 p = glm::dvec3(o) + t * glm::dvec3(d);
      const glm::dvec3 normal = glm::normalize(p - glm::dvec3(kSphereCentre));
      const double lambert = 0.3 + 0.7 * std::abs(glm::dot(normal, glm::dvec3(d)));
      const glm::dvec3 base(0.95, 0.35, 0.2);
      for (int c = 0; c < 3; ++c) {
        const std::uint8_t byte = toByte(float(base[c] * lambert));
        g.rgb8[3 * i + std::size_t(c)] = byte;
        g.colour[i][c] = float(byte) / 255.0f;
      }
      g.distance[i] = float(t);
      const glm::dvec4 clip = viewProjection * glm::dvec4(p, 1.0);
      g.depth[i] = float((clip.z / clip.w + 1.0) * 0.5);
      ++g.pixels;
    }
  }
  return g;
}

// A 2D texture from top-row-first data (GL's row 0 is the bottom).
unsigned int uploadFlipped(const void* data, GLenum internal, GLenum format, GLenum type, std::size_t pixelBytes) {
  std::vector<std::uint8_t> flipped(std::size_t(kSize) * std::size_t(kSize) * pixelBytes);
  const auto* src = static_cast<const std::uint8_t*>(data);
  const std::size_t row = std::size_t(kSize) * pixelBytes;
  for (int y = 0; y < kSize; ++y) {
    std::copy_n(src + std::size_t(kSize - 1 - y) * row, row, flipped.data() + std::size_t(y) * row);
  }
  unsigned int tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GLint(internal), kSize, kSize, 0, format, type, flipped.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
  return tex;
}

Image renderCpu(const Volume& volume, const TransferFunction& tf, const RenderSettings& s, const Camera& camera,
                const SphereGeometry& g) {
  const Tracer tracer(volume, tf, s);
  ImageRenderOptions options;
  options.geometry = GeometryLayer{g.distance.data(), g.colour.data()};
  return tracer.render(camera, kSize, kSize, options);
}

int channelDelta(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, std::size_t i) {
  int d = 0;
  for (std::size_t c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a[3 * i + c]) - int(b[3 * i + c])));
  return d;
}

class DepthCompositing : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string error;
    context_ = gl::createContext(gl::ContextKind::OSMesa, glm::ivec2(kSize), "depth", error);
    if (!context_) contextError_ = new std::string(error);
  }
  static void TearDownTestSuite() {
    context_.reset();
    delete contextError_;
    contextError_ = nullptr;
  }
  void SetUp() override {
    if (!context_) GTEST_FAIL() << "no OSMesa context: " << (contextError_ ? *contextError_ : "");
    context_->makeCurrent();
  }

  // The volume pass over the analytic geometry; useDepth off shows the Fig. 12 bug.
  std::vector<std::uint8_t> renderGl(const Volume& volume, const TransferFunction& tf, const RenderSettings& s,
                                     const Camera& camera, const SphereGeometry& g, bool useDepth) {
    VolumePass pass;
    pass.setVolume(volume);
    pass.setTransferFunction(tf);
    pass.setSettings(s, {});
    EXPECT_TRUE(pass.program().usable()) << pass.program().lastError();
    gl::Framebuffer target(glm::ivec2(kSize), gl::DepthFormat::Depth32F);
    EXPECT_TRUE(target.ready()) << target.error();
    GeometryInput input;
    input.colorTexture = uploadFlipped(g.rgb8.data(), GL_RGB8, GL_RGB, GL_UNSIGNED_BYTE, 3);
    input.depthTexture = uploadFlipped(g.depth.data(), GL_R32F, GL_RED, GL_FLOAT, 4);
    input.useDepth = useDepth;
    target.bind();
    const View view = pinholeView(camera.eye, camera.target, camera.up, camera.fovDegrees, glm::ivec2(kSize));
    EXPECT_TRUE(pass.draw(view, input));
    glFinish();
    std::vector<std::uint8_t> out = target.readPixelsRgb8();
    glDeleteTextures(1, &input.colorTexture);
    glDeleteTextures(1, &input.depthTexture);
    return out;
  }

  static std::unique_ptr<gl::GlContext> context_;
  static std::string* contextError_;
};
std::unique_ptr<gl::GlContext> DepthCompositing::context_;
std::string* DepthCompositing::contextError_ = nullptr;

// Knife-edge pixels (§8) of a hybrid image: the CPU image moves by more than 1/255 when the
// camera is translated by 1e-5 (the geometry recomputed for it) or the geometry distance moves
// by 1e-5.
std::vector<bool> knifeEdges(const Volume& volume, const TransferFunction& tf, const RenderSettings& s,
                             const Camera& camera, const Image& reference) {
  std::vector<bool> exempt(reference.pixels.size(), false);
  auto mark = [&](const Image& moved) {
    for (std::size_t i = 0; i < exempt.size(); ++i) {
      const glm::vec3 d =
          glm::abs(glm::clamp(moved.pixels[i], 0.0f, 1.0f) - glm::clamp(reference.pixels[i], 0.0f, 1.0f));
      if (std::max({d.x, d.y, d.z}) > 1.0f / 255.0f) exempt[i] = true;
    }
  };
  for (const float sign : {1.0f, -1.0f}) {
    for (const glm::vec3 axis : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1)}) {
      Camera moved = camera;
      moved.eye += axis * (sign * 1e-5f);
      moved.target += axis * (sign * 1e-5f);
      mark(renderCpu(volume, tf, s, moved, analyticSphere(moved)));
    }
    SphereGeometry g = analyticSphere(camera);
    for (float& t : g.distance) t += sign * 1e-5f;
    mark(renderCpu(volume, tf, s, camera, g));
  }
  return exempt;
}

TEST_F(DepthCompositing, GlEqualsCpuWithGeometryInside) {
  const Volume volume = makeBuiltinVolume("sphere");
  const TransferFunction tf = fogTf();
  const Camera camera = testCamera();
  const SphereGeometry g = analyticSphere(camera);
  ASSERT_GT(g.pixels, 200u) << "the geometry sphere should cover a good part of the image";
  std::cout << "geometry sphere covers " << g.pixels << " of " << kSize * kSize << " pixels\n";
  for (const RenderSettings& s : test::everyMethodUnlitAndLit()) {
    const std::string name = std::string(toString(s.compositing)) + (s.lighting ? " lit" : " unlit");
    SCOPED_TRACE(name);
    const Image cpuFloat = renderCpu(volume, tf, s, camera, g);
    const std::vector<std::uint8_t> cpu = toRgb8(cpuFloat);
    const std::vector<std::uint8_t> gl = renderGl(volume, tf, s, camera, g, true);
    ASSERT_EQ(gl.size(), cpu.size());
    std::vector<bool> exempt;
    int maxDelta = 0, maxNotExempt = 0;
    std::size_t within1 = 0, over2 = 0, exempted = 0;
    for (std::size_t i = 0; i < cpu.size() / 3; ++i) maxDelta = std::max(maxDelta, channelDelta(gl, cpu, i));
    if (maxDelta > 2) exempt = knifeEdges(volume, tf, s, camera, cpuFloat);
    for (std::size_t i = 0; i < cpu.size() / 3; ++i) {
      const int d = channelDelta(gl, cpu, i);
      within1 += d <= 1 ? 1u : 0u;
      if (d > 2) {
        ++over2;
        if (!exempt.empty() && exempt[i]) {
          ++exempted;
          continue;
        }
      }
      maxNotExempt = std::max(maxNotExempt, d);
    }
    const double fraction = double(within1) / double(cpu.size() / 3);
    std::cout << "  depth on, " << std::left << std::setw(16) << name << " max |Δ| " << maxDelta << "/255 ("
              << maxNotExempt << "/255 outside " << exempted << " knife-edge px), " << std::fixed
              << std::setprecision(3) << 100.0 * fraction << " % within 1/255\n";
    EXPECT_LE(maxNotExempt, 2);
    EXPECT_GE(fraction, 0.999);
  }
}

TEST_F(DepthCompositing, WithoutDepthTheVolumeBehindIsDrawnOverTheGeometry) {
  const Volume volume = makeBuiltinVolume("sphere");
  const TransferFunction tf = fogTf();
  const Camera camera = testCamera();
  const SphereGeometry g = analyticSphere(camera);
  RenderSettings s;  // Accumulate
  const std::vector<std::uint8_t> cpu = toRgb8(renderCpu(volume, tf, s, camera, g));
  const std::vector<std::uint8_t> withDepth = renderGl(volume, tf, s, camera, g, true);
  const std::vector<std::uint8_t> withoutDepth = renderGl(volume, tf, s, camera, g, false);
  double sumOn = 0, sumOff = 0;
  int maxOff = 0, maxOffOutside = 0;
  for (std::size_t i = 0; i < cpu.size() / 3; ++i) {
    if (std::isfinite(g.distance[i])) {
      sumOn += channelDelta(withDepth, cpu, i);
      sumOff += channelDelta(withoutDepth, cpu, i);
      maxOff = std::max(maxOff, channelDelta(withoutDepth, cpu, i));
    } else {
      maxOffOutside = std::max(maxOffOutside, channelDelta(withoutDepth, cpu, i));
    }
  }
  const double meanOn = sumOn / double(g.pixels), meanOff = sumOff / double(g.pixels);
  std::cout << "over the sphere's " << g.pixels << " pixels: mean |Δ| vs CPU with depth " << meanOn
            << "/255, without depth " << meanOff << "/255 (max " << maxOff << "/255); away from it, without depth, max "
            << maxOffOutside << "/255\n";
  EXPECT_LT(meanOn, 1.0);
  EXPECT_GT(meanOff, 20.0) << "ignoring the depth should draw the fog behind the sphere over it";
  EXPECT_GT(maxOff, 50);
  EXPECT_LE(maxOffOutside, 2) << "away from the geometry the depth makes no difference";
}

// The lazily built textures' tests: the sphere (uint8) in a VolumePass drawing 32² frames of the
// fog TF into a depth target, frame(settings) giving the pixels.
struct LazyTextureRig {
  Volume volume = makeBuiltinVolume("sphere");
  View view;
  gl::Framebuffer target{glm::ivec2(32), gl::DepthFormat::Depth32F};
  VolumePass pass;
  RenderSettings unlit, lit;

  explicit LazyTextureRig(VolumeFilter filter) {
    const Camera camera = testCamera();
    view = pinholeView(camera.eye, camera.target, camera.up, camera.fovDegrees, glm::ivec2(32));
    pass.setVolume(volume);
    pass.setTransferFunction(fogTf());
    pass.setFilter(filter);
    unlit.lighting = false;
    lit = unlit;
    lit.lighting = true;
  }
  std::vector<std::uint8_t> frame(const RenderSettings& s) {
    pass.setSettings(s, {});
    target.bind();
    EXPECT_TRUE(pass.draw(view, GeometryInput{})) << pass.problem();
    glFinish();
    return target.readPixelsRgb8();
  }
};

// The lit hardware path's gradient texture (8 bytes a voxel, ~45 ms for the MRI) is built by the
// first frame that reads it, not by the volume's upload: never in an unlit or exact session, then
// when lighting turns on (and read: the program is the one that takes it), given back when a frame
// no longer reads it, and built again, the same, when one does.
TEST_F(DepthCompositing, TheGradientTextureIsBuiltOnlyForLitHardwareFrames) {
  LazyTextureRig rig(VolumeFilter::Hardware);
  ASSERT_EQ(rig.volume.dtype(), DType::UInt8);
  ASSERT_TRUE(rig.target.ready()) << rig.target.error();
  EXPECT_FALSE(rig.pass.gradientTextureBuilt()) << "built by the volume's upload";
  const std::vector<std::uint8_t> unlitImage = rig.frame(rig.unlit);
  EXPECT_FALSE(rig.pass.gradientTextureBuilt()) << "built for an unlit frame";
  const std::vector<std::uint8_t> litImage = rig.frame(rig.lit);
  EXPECT_TRUE(rig.pass.gradientTextureBuilt());
  EXPECT_TRUE(rig.pass.gradientTextureInUse());
  EXPECT_NE(litImage, unlitImage) << "lighting changed nothing";
  rig.frame(rig.unlit);
  EXPECT_FALSE(rig.pass.gradientTextureBuilt()) << "kept after lighting was turned off";
  rig.pass.setFilter(VolumeFilter::Exact);
  rig.frame(rig.lit);
  EXPECT_FALSE(rig.pass.gradientTextureBuilt()) << "built for the exact path, which never reads it";
  EXPECT_FALSE(rig.pass.gradientTextureInUse());
  rig.pass.setFilter(VolumeFilter::Hardware);
  EXPECT_EQ(rig.frame(rig.lit), litImage) << "the rebuilt texture gave another image";
  EXPECT_TRUE(rig.pass.gradientTextureInUse());
  // A new volume drops it until a lit hardware frame asks again.
  rig.pass.setVolume(rig.volume);
  EXPECT_FALSE(rig.pass.gradientTextureBuilt());
  EXPECT_EQ(rig.frame(rig.lit), litImage);
  EXPECT_TRUE(rig.pass.gradientTextureBuilt());
}

// The lit exact path's x-lines (4 bytes a voxel) likewise: built on the first lit exact Accumulate
// frame, freed when no frame reads them, and rebuilt to the same image.
TEST_F(DepthCompositing, TheLineBufferIsBuiltOnlyForLitExactFrames) {
  LazyTextureRig rig(VolumeFilter::Exact);
  ASSERT_EQ(rig.volume.dtype(), DType::UInt8);
  ASSERT_TRUE(rig.target.ready()) << rig.target.error();
  RenderSettings litMaximum = rig.lit;
  litMaximum.compositing = Compositing::Maximum;
  EXPECT_FALSE(rig.pass.lineTextureBuilt()) << "built by the volume's upload";
  rig.frame(rig.unlit);
  EXPECT_FALSE(rig.pass.lineTextureBuilt()) << "built for an unlit frame";
  rig.frame(litMaximum);
  EXPECT_FALSE(rig.pass.lineTextureBuilt()) << "built for a method that shades once a ray at most";
  const std::vector<std::uint8_t> litImage = rig.frame(rig.lit);
  EXPECT_TRUE(rig.pass.lineTextureBuilt());
  rig.pass.setFilter(VolumeFilter::Hardware);
  rig.frame(rig.lit);
  EXPECT_FALSE(rig.pass.lineTextureBuilt()) << "kept for the hardware path, which never reads it";
  rig.pass.setFilter(VolumeFilter::Exact);
  EXPECT_EQ(rig.frame(rig.lit), litImage) << "the rebuilt lines gave another image";
  EXPECT_TRUE(rig.pass.lineTextureBuilt());
  rig.pass.setVolume(rig.volume);
  EXPECT_FALSE(rig.pass.lineTextureBuilt()) << "kept across a new volume";
  EXPECT_EQ(rig.frame(rig.lit), litImage);
}

// ---- the real frame path: GeometryPass depth into VolumePass ----------------------------------

// Pixel (x right, y down from the top) where world point p lands.
glm::ivec2 projectToPixel(const View& view, glm::vec3 p) {
  const glm::vec4 clip = view.projection * view.view * glm::vec4(p, 1.0f);
  const glm::vec2 ndc = glm::vec2(clip) / clip.w;
  return glm::ivec2(int(std::floor((ndc.x + 1.0f) * 0.5f * float(view.viewport.z))),
                    int(std::floor((1.0f - ndc.y) * 0.5f * float(view.viewport.w))));
}

TEST_F(DepthCompositing, FrameRendererShowsGeometryInFrontAndHidesItBehind) {
  const Volume volume = makeBuiltinVolume("sphere");
  // Opaque green where the density passes 0.5: a solid ball of radius 0.4.
  const TransferFunction solid({ControlPoint{0.0f, glm::vec4(0.0f)}, ControlPoint{0.3f, glm::vec4(0.0f)},
                                ControlPoint{0.5f, glm::vec4(0.2f, 0.9f, 0.3f, 1.0f)},
                                ControlPoint{1.0f, glm::vec4(0.2f, 0.9f, 0.3f, 1.0f)}});
  const Camera camera = testCamera();
  const glm::vec3 towardsEye = glm::normalize(camera.eye - camera.target);
  GeometryList list;
  SphereInstance front, behind;
  const glm::vec3 right = glm::normalize(glm::cross(-towardsEye, camera.up));
  // Apart on the screen (left and right of the middle), one in front of the ball, one inside it.
  front.centre = towardsEye * 0.55f - right * 0.12f;  // between the ball (radius 0.4) and the eye
  front.radius = 0.06f;
  front.colour = glm::vec4(1.0f, 0.1f, 0.1f, 1.0f);
  behind.centre = -towardsEye * 0.2f + right * 0.15f;  // inside the ball, beyond its centre
  behind.radius = 0.1f;
  behind.colour = glm::vec4(1.0f, 0.1f, 0.1f, 1.0f);
  list.spheres = {front, behind};
  const GeometryList none;

  const glm::ivec2 size(kSize);
  FrameRenderer renderer;
  renderer.volume().setVolume(volume);
  renderer.volume().setTransferFunction(solid);
  renderer.volume().setSettings(RenderSettings{}, {});
  gl::Framebuffer target(size, gl::DepthFormat::Depth24);
  ASSERT_TRUE(target.ready()) << target.error();
  const View view = pinholeView(camera.eye, camera.target, camera.up, camera.fovDegrees, size);
  auto draw = [&](const GeometryList& geometry, bool depthCompositing) {
    target.bind();
    glClearColor(0.68f, 0.68f, 0.68f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    FrameInput in;
    in.geometry = &geometry;
    in.depthCompositing = depthCompositing;
    renderer.render({view}, RenderTarget{target.id(), size}, in);
    glFinish();
    return target.readPixelsRgb8();
  };
  // The target's window depth at a pixel (x right, y down) after a frame.
  auto depthAt = [&](glm::ivec2 p) {
    target.bind();
    float d = -1.0f;
    glReadPixels(p.x, kSize - 1 - p.y, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &d);
    return d;
  };
  const std::vector<std::uint8_t> volumeOnly = draw(none, true);
  const std::vector<std::uint8_t> hybrid = draw(list, true);
  // The volume pass carries the opaque geometry's depth on into the target, so the translucent
  // geometry drawn after it (the virtual screen, ghost samples) is hidden behind it (GL writes
  // depth only with the depth test on; the pass once switched it off, and the target kept 1).
  const float frontDepth = depthAt(projectToPixel(view, front.centre)), cornerDepth = depthAt({0, 0});
  std::cout << "target depth after the frame: front sphere " << frontDepth << ", empty corner " << cornerDepth << "\n";
  EXPECT_LT(frontDepth, 0.999f) << "the volume pass did not write the geometry's depth on";
  EXPECT_GT(frontDepth, 0.0f);
  EXPECT_EQ(cornerDepth, 1.0f);
  const std::vector<std::uint8_t> broken = draw(list, false);

  auto at = [&](const std::vector<std::uint8_t>& img, glm::ivec2 p) {
    const std::size_t i = (std::size_t(p.y) * std::size_t(kSize) + std::size_t(p.x)) * 3;
    return glm::ivec3(img[i], img[i + 1], img[i + 2]);
  };
  const glm::ivec2 frontPixel = projectToPixel(view, front.centre);
  const glm::ivec2 behindPixel = projectToPixel(view, behind.centre);
  const glm::ivec3 f = at(hybrid, frontPixel), b = at(hybrid, behindPixel), v = at(volumeOnly, behindPixel);
  const glm::ivec3 fb = at(broken, frontPixel);
  std::cout << "front sphere pixel (" << frontPixel.x << "," << frontPixel.y << "): " << f.x << "," << f.y << "," << f.z
            << " (depth compositing off: " << fb.x << "," << fb.y << "," << fb.z << "); behind sphere pixel ("
            << behindPixel.x << "," << behindPixel.y << "): " << b.x << "," << b.y << "," << b.z << ", volume alone "
            << v.x << "," << v.y << "," << v.z << "\n";
  // In front: the sphere's red, lit (ambient 0.3 at the least), not the volume's green.
  EXPECT_GT(f.x, 70);
  EXPECT_LT(f.y, 40);
  EXPECT_GT(f.x, f.y + 50);
  // Behind: hidden by the opaque ball; the pixel is the volume's, as if the sphere were not there.
  EXPECT_GT(b.y, b.x + 50) << "the sphere behind the opaque volume shows through";
  EXPECT_LE(std::abs(b.x - v.x) + std::abs(b.y - v.y) + std::abs(b.z - v.z), 3);
  // Everywhere away from the front sphere's disc, the frame is the volume alone.
  const float discPixels = front.radius / glm::length(front.centre - camera.eye) /
                           std::tan(glm::radians(camera.fovDegrees) * 0.5f) * float(kSize) * 0.5f;
  int maxAway = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      if (glm::length(glm::vec2(x - frontPixel.x, y - frontPixel.y)) < discPixels + 2.0f) continue;
      const std::size_t i = std::size_t(y) * std::size_t(kSize) + std::size_t(x);
      maxAway = std::max(maxAway, channelDelta(hybrid, volumeOnly, i));
    }
  }
  EXPECT_LE(maxAway, 1) << "the sphere behind the volume changed the image";
  // Depth compositing off (Fig. 12): the volume is drawn over the front sphere.
  EXPECT_GT(fb.y, fb.x) << "without depth compositing the volume should cover the sphere in front of it";
}

}  // namespace
}  // namespace vvrt::engine
