// ctest-labels: unit gl
// Desktop stereo (render/view.h): two parallel eyes ±s/2 along the camera's right vector with
// asymmetric frusta that meet at the convergence distance c. A point on the axis at depth z then
// lands f·s·(1/z − 1/c) pixels further right in the left eye than in the right eye, with
// f = H/(2·tan(fov/2)) (zero at z = c, crossed in front of it, uncrossed behind). Measured on real
// frames: an opaque marker drawn by FrameRenderer into side-by-side viewports, located by its
// centroid in each half. Also: asymmetricProjection with symmetric angles is glm::perspective.
#include <gtest/gtest.h>

#include <glad/gl.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/engine/gl/framebuffer.h"
#include "vvrt/engine/gl/gl_context.h"
#include "vvrt/engine/render/frame_renderer.h"
#include "vvrt/engine/render/geometry_pass.h"
#include "vvrt/engine/render/view.h"
#include "vvrt/tests/support/lsan_mesa.h"

namespace vvrt::engine {
namespace {

TEST(Stereo, AsymmetricProjectionWithSymmetricAnglesIsPerspective) {
  for (const float fovDegrees : {30.0f, 60.0f, 90.0f}) {
    for (const float aspect : {1.0f, 1.6f, 0.75f}) {
      const float halfV = glm::radians(fovDegrees) * 0.5f;
      const float halfH = std::atan(std::tan(halfV) * aspect);
      const glm::mat4 a = asymmetricProjection(-halfH, halfH, halfV, -halfV, 0.01f, 100.0f);
      const glm::mat4 p = glm::perspective(glm::radians(fovDegrees), aspect, 0.01f, 100.0f);
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
          EXPECT_NEAR(a[c][r], p[c][r], 1e-5f * std::max(1.0f, std::abs(p[c][r])))
              << "fov " << fovDegrees << " aspect " << aspect << " element [" << c << "][" << r << "]";
        }
      }
    }
  }
}

TEST(Stereo, EyesAreSeparatedAlongRightAndFrustaMeetAtConvergence) {
  const glm::vec3 eye(0.3f, 0.2f, 2.0f), target(0.0f), up(0, 1, 0);
  const std::vector<View> v = stereoViews(eye, target, up, 40.0f, glm::ivec2(160, 120), 0.2f, 2.0f);
  ASSERT_EQ(v.size(), 2u);
  const glm::vec3 F = glm::normalize(target - eye), R = glm::normalize(glm::cross(F, up));
  EXPECT_NEAR(glm::length(v[0].eyePosition() - (eye - R * 0.1f)), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(v[1].eyePosition() - (eye + R * 0.1f)), 0.0f, 1e-5f);
  // A point on the cyclopean axis at the convergence distance is at the same NDC in both eyes:
  // the middle of each image.
  const glm::vec3 p = eye + F * 2.0f;
  for (const View& view : v) {
    const glm::vec4 clip = view.projection * view.view * glm::vec4(p, 1.0f);
    EXPECT_NEAR(clip.x / clip.w, 0.0f, 1e-5f);
    EXPECT_NEAR(clip.y / clip.w, 0.0f, 1e-5f);
  }
}

// The centroid (x, in pixels from the left of the half) of the marker's red pixels in columns
// [x0, x0 + w) of a row-0-top RGB8 image; -1 when none.
double markerCentroidX(const std::vector<std::uint8_t>& rgb, int width, int height, int x0, int w, int& count) {
  double sum = 0;
  count = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = x0; x < x0 + w; ++x) {
      const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
      const int r = rgb[i], g = rgb[i + 1], b = rgb[i + 2];
      if (r > 50 && r > 2 * g && r > 2 * b) {
        sum += double(x - x0) + 0.5;
        ++count;
      }
    }
  }
  return count ? sum / count : -1.0;
}

TEST(Stereo, MarkerDisparityIsFocalTimesSeparationTimesInverseDepthDifference) {
  const glm::ivec2 eyeSize(160, 160);
  const glm::ivec2 size(2 * eyeSize.x, eyeSize.y);
  std::string error;
  auto context = gl::createContext(gl::ContextKind::OSMesa, size, "stereo", error);
  ASSERT_NE(context, nullptr) << error;
  {
    FrameRenderer renderer;
    gl::Framebuffer target(size, gl::DepthFormat::Depth24);
    ASSERT_TRUE(target.ready()) << target.error();

    const glm::vec3 eye(0.4f, 0.3f, 2.5f), lookAt(0.0f), up(0, 1, 0);
    const float fov = 40.0f, separation = 0.2f, convergence = 2.0f;
    const glm::vec3 F = glm::normalize(lookAt - eye);
    const double focal = double(eyeSize.y) / (2.0 * std::tan(glm::radians(double(fov)) * 0.5));
    std::vector<View> views = stereoViews(eye, lookAt, up, fov, eyeSize, separation, convergence);
    views[1].viewport.x = eyeSize.x;  // side by side, as the desktop's sbs mode

    for (const float z : {convergence, 1.2f, 1.6f, 3.0f, 4.0f}) {
      GeometryList list;
      SphereInstance marker;
      marker.centre = eye + F * z;
      marker.radius = 0.04f * z;  // about the same size (9 px radius) on screen at every depth
      marker.colour = glm::vec4(1.0f, 0.05f, 0.05f, 1.0f);
      list.spheres.push_back(marker);
      FrameInput in;
      in.geometry = &list;
      in.showPreview = false;  // the geometry alone
      target.bind();
      glClearColor(0.68f, 0.68f, 0.68f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      renderer.render(views, RenderTarget{target.id(), size}, in);
      glFinish();
      const std::vector<std::uint8_t> rgb = target.readPixelsRgb8();
      int nLeft = 0, nRight = 0;
      const double xLeft = markerCentroidX(rgb, size.x, size.y, 0, eyeSize.x, nLeft);
      const double xRight = markerCentroidX(rgb, size.x, size.y, eyeSize.x, eyeSize.x, nRight);
      ASSERT_GT(nLeft, 20) << "marker not found in the left eye at z = " << z;
      ASSERT_GT(nRight, 20) << "marker not found in the right eye at z = " << z;
      const double measured = xLeft - xRight;
      const double expected = focal * separation * (1.0 / z - 1.0 / convergence);
      std::cout << "z " << z << ": left x " << xLeft << ", right x " << xRight << " (" << nLeft << "/" << nRight
                << " px): disparity " << measured << " px, expected " << expected << " px\n";
      EXPECT_NEAR(measured, expected, 0.35) << "z = " << z;
      if (z == convergence) {
        EXPECT_NEAR(xLeft, eyeSize.x * 0.5, 0.35) << "at the convergence distance the marker is mid-image";
      }
    }
  }
}

}  // namespace
}  // namespace vvrt::engine
