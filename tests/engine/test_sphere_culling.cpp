// ctest-labels: unit
// The sphere occlusion culling on the CPU, against the one thing it promises: a sphere it leaves
// out is the nearest surface at no pixel centre. "Nearest" is found here by casting each pixel
// centre's eye ray at every sphere (in double precision), for perspective and orthographic
// views: a sphere fully behind a nearer one is culled, one that shows at a single pixel centre
// is kept, also when its visible sliver lies across a 2×2 cell's border, and in random scenes no
// sphere that owns a pixel is dropped (while many hidden ones are).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "vvrt/engine/render/geometry_list.h"
#include "vvrt/engine/render/sphere_culling.h"
#include "vvrt/engine/render/view.h"

namespace vvrt::engine {
namespace {

constexpr glm::ivec2 kSize{96, 64};

enum class Projection { Perspective, Orthographic };

std::string nameOf(const testing::TestParamInfo<Projection>& info) {
  return info.param == Projection::Perspective ? "Perspective" : "Orthographic";
}

// The eye at (0, 0, 5) looking down −z; the orthographic view shows a 4 × 4·h/w window.
View viewFor(Projection projection) {
  View v;
  v.view = glm::lookAt(glm::vec3(0, 0, 5), glm::vec3(0), glm::vec3(0, 1, 0));
  const float aspect = float(kSize.x) / float(kSize.y);
  v.projection = projection == Projection::Perspective
                     ? glm::perspective(glm::radians(40.0f), aspect, 0.1f, 50.0f)
                     : glm::ortho(-2.0f, 2.0f, -2.0f / aspect, 2.0f / aspect, 0.1f, 50.0f);
  v.viewport = {0, 0, kSize.x, kSize.y};
  return v;
}

// The eye ray through pixel (px, py)'s centre (GL window convention, y up), in eye space.
void pixelRay(const View& v, int px, int py, glm::dvec3& origin, glm::dvec3& direction) {
  const glm::dmat4 inverse = glm::inverse(glm::dmat4(v.projection));
  const glm::dvec2 ndc((px + 0.5) / kSize.x * 2.0 - 1.0, (py + 0.5) / kSize.y * 2.0 - 1.0);
  const glm::dvec4 nearPoint = inverse * glm::dvec4(ndc, -1.0, 1.0);
  const glm::dvec4 farPoint = inverse * glm::dvec4(ndc, 1.0, 1.0);
  origin = glm::dvec3(nearPoint) / nearPoint.w;
  direction = glm::normalize(glm::dvec3(farPoint) / farPoint.w - origin);
}

// The index of the sphere each pixel centre's ray meets first (none where it meets none).
std::vector<std::optional<std::size_t>> nearestPerPixel(const std::vector<SphereInstance>& spheres, const View& v) {
  std::vector<glm::dvec3> centres;
  for (const SphereInstance& s : spheres) centres.push_back(glm::dvec3(glm::dmat4(v.view) * glm::dvec4(s.centre, 1.0)));
  std::vector<std::optional<std::size_t>> nearest(std::size_t(kSize.x * kSize.y));
  for (int py = 0; py < kSize.y; ++py) {
    for (int px = 0; px < kSize.x; ++px) {
      glm::dvec3 o, d;
      pixelRay(v, px, py, o, d);
      double best = INFINITY;
      for (std::size_t i = 0; i < spheres.size(); ++i) {
        const glm::dvec3 m = o - centres[i];
        const double b = glm::dot(m, d), r = spheres[i].radius;
        const glm::dvec3 closest = m - b * d;
        const double h2 = r * r - glm::dot(closest, closest);
        if (h2 < 0.0) continue;
        const double t = -b - std::sqrt(h2);
        if (t > 0.0 && t < best) {
          best = t;
          nearest[std::size_t(py * kSize.x + px)] = i;
        }
      }
    }
  }
  return nearest;
}

// Which of `spheres` the culling keeps (matched by position in the list: the culling keeps order).
std::vector<bool> keptBy(const std::vector<SphereInstance>& spheres, const View& v) {
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    EXPECT_EQ(spheres[i].colour.x, float(i)) << "the test numbers its spheres by colour";
  }
  SphereCulling culling;
  std::vector<SphereInstance> out;
  culling.cull(spheres, v, out);
  std::vector<bool> kept(spheres.size(), false);
  float previous = -1.0f;
  for (const SphereInstance& s : out) {
    EXPECT_GT(s.colour.x, previous) << "kept spheres stay in their order";
    previous = s.colour.x;
    kept[std::size_t(s.colour.x)] = true;
  }
  return kept;
}

SphereInstance sphere(glm::vec3 centre, float radius, std::size_t number) {
  return {centre, radius, glm::vec4(float(number), 0.5f, 0.5f, 1.0f)};
}

// How many spheres own at least one pixel centre and were dropped (must be none).
std::size_t visibleButCulled(const std::vector<SphereInstance>& spheres, const View& v, const std::vector<bool>& kept) {
  std::vector<bool> visible(spheres.size(), false);
  for (const auto& n : nearestPerPixel(spheres, v)) {
    if (n) visible[*n] = true;
  }
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < spheres.size(); ++i) wrong += visible[i] && !kept[i] ? 1 : 0;
  return wrong;
}

class SphereCullingTest : public testing::TestWithParam<Projection> {};

TEST_P(SphereCullingTest, ASphereFullyBehindANearerOneIsCulled) {
  const View v = viewFor(GetParam());
  const std::vector<SphereInstance> spheres = {sphere({0, 0, 1}, 0.8f, 0), sphere({0.1f, -0.1f, -1}, 0.3f, 1)};
  const std::vector<bool> kept = keptBy(spheres, v);
  EXPECT_TRUE(kept[0]);
  EXPECT_FALSE(kept[1]);
  EXPECT_EQ(visibleButCulled(spheres, v, kept), 0u);
}

TEST_P(SphereCullingTest, AFartherSphereIsKeptWhenItIsTheNearerOne) {
  // The same two spheres with the small one in front: nothing hides anything.
  const View v = viewFor(GetParam());
  const std::vector<SphereInstance> spheres = {sphere({0, 0, -1}, 0.8f, 0), sphere({0.1f, -0.1f, 1}, 0.3f, 1)};
  const std::vector<bool> kept = keptBy(spheres, v);
  EXPECT_TRUE(kept[0]);
  EXPECT_TRUE(kept[1]);
}

TEST_P(SphereCullingTest, APartlyVisibleSphereIsNeverCulled) {
  // A small sphere behind a large one, moved out from behind it in steps of a tenth of a pixel:
  // wherever it owns a pixel centre it is kept, and while it is well inside it is culled.
  const View v = viewFor(GetParam());
  const SphereInstance front = sphere({0, 0, 1}, 0.6f, 0);
  std::size_t culled = 0, shown = 0;
  for (int step = 0; step <= 120; ++step) {
    const float x = 0.25f + 0.005f * float(step);
    const std::vector<SphereInstance> spheres = {front, sphere({x, 0.02f, -0.5f}, 0.2f, 1)};
    const std::vector<bool> kept = keptBy(spheres, v);
    ASSERT_EQ(visibleButCulled(spheres, v, kept), 0u) << "back sphere at x = " << x;
    culled += kept[1] ? 0 : 1;
    const auto nearest = nearestPerPixel(spheres, v);
    shown += std::count(nearest.begin(), nearest.end(), std::optional<std::size_t>(1)) > 0 ? 1 : 0;
  }
  EXPECT_GT(culled, 0u) << "hidden positions are culled";
  EXPECT_GT(shown, 0u) << "the sweep reaches positions where the back sphere shows";
}

TEST_P(SphereCullingTest, IsConservativeAcrossCellBorders) {
  // Many small spheres just behind a wall of large ones, along its upper outline at positions
  // that step by fractions of a pixel (so they fall at every phase of the 2×2 cells), some
  // hidden, some showing a sliver: none that owns a pixel centre is dropped.
  const View v = viewFor(GetParam());
  std::vector<SphereInstance> spheres;
  for (int i = 0; i < 5; ++i) spheres.push_back(sphere({-1.2f + 0.6f * float(i), 0.0f, 1.0f}, 0.35f, spheres.size()));
  for (int k = 0; k < 64; ++k) {
    const float x = -1.3f + 2.6f * float(k) / 63.0f;
    const float y = 0.22f + 0.002f * float(k % 16);
    spheres.push_back(sphere({x, y, 0.8f}, 0.12f, spheres.size()));
  }
  const std::vector<bool> kept = keptBy(spheres, v);
  EXPECT_EQ(visibleButCulled(spheres, v, kept), 0u);
}

TEST_P(SphereCullingTest, RandomScenesDropNoVisibleSphereAndManyHiddenOnes) {
  const View v = viewFor(GetParam());
  std::mt19937 random(7);
  std::uniform_real_distribution<float> position(-1.5f, 1.5f), depth(-2.0f, 2.0f), radius(0.04f, 0.25f);
  for (int scene = 0; scene < 4; ++scene) {
    std::vector<SphereInstance> spheres;
    for (int i = 0; i < 600; ++i) {
      spheres.push_back(sphere({position(random), position(random) * 0.7f, depth(random)}, radius(random), i));
    }
    const std::vector<bool> kept = keptBy(spheres, v);
    EXPECT_EQ(visibleButCulled(spheres, v, kept), 0u) << "scene " << scene;
    std::vector<bool> visible(spheres.size(), false);
    for (const auto& n : nearestPerPixel(spheres, v)) {
      if (n) visible[*n] = true;
    }
    std::size_t hidden = 0, hiddenCulled = 0;
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      if (visible[i]) continue;
      ++hidden;
      hiddenCulled += kept[i] ? 0 : 1;
    }
    // The bounds are conservative, so not every hidden sphere is found; here 45–50 % are. A third
    // is the floor: below it the culling has stopped doing its job.
    EXPECT_GT(hiddenCulled * 3, hidden) << "scene " << scene << ": hidden spheres are found";
  }
}

TEST_P(SphereCullingTest, OffScreenSpheresAreDroppedAndNearPlaneOnesKept) {
  const View v = viewFor(GetParam());
  const std::vector<SphereInstance> spheres = {
      sphere({0, 0, 1}, 0.8f, 0),       // a large hider
      sphere({30, 0, 0}, 0.2f, 1),      // far off to the side
      sphere({0, 0, 4.88f}, 0.03f, 2),  // reaching to within 0.09 of the eye (near plane 0.1)
      sphere({0, 0, -1}, 0.0f, 3),      // no radius: kept, never hides
  };
  const std::vector<bool> kept = keptBy(spheres, v);
  EXPECT_TRUE(kept[0]);
  EXPECT_FALSE(kept[1]);
  EXPECT_TRUE(kept[2]);
  EXPECT_TRUE(kept[3]);
}

TEST(SphereCulling, ADegenerateProjectionKeepsEverything) {
  View v = viewFor(Projection::Perspective);
  v.projection = glm::mat4(0.0f);
  const std::vector<SphereInstance> spheres = {sphere({0, 0, 1}, 0.8f, 0), sphere({0, 0, -1}, 0.3f, 1)};
  const std::vector<bool> kept = keptBy(spheres, v);
  EXPECT_TRUE(kept[0]);
  EXPECT_TRUE(kept[1]);
}

INSTANTIATE_TEST_SUITE_P(Views, SphereCullingTest, testing::Values(Projection::Perspective, Projection::Orthographic),
                         nameOf);

}  // namespace
}  // namespace vvrt::engine
