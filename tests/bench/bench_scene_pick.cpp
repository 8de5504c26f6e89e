// Picking through Embree (issue 14 item 5): the teaching scene's geometry (buildTeachingScene of
// a traced virtual screen) in one SceneShapes BVH, as LiveScene::pick holds it. Figures:
//   BM_Pick/<samples>:     one pick query (LiveScene::pick's path) at ~10^4, 10^5, 10^6 samples;
//   BM_Rebuild/<samples>:  what a changed virtual screen costs the query: the geometry list built
//                          from the traced rays and the BVH built over it (the trace itself is the
//                          session's, timed by bench_inner_loop).
// Prints figures; asserts nothing about time (docs/performance.md quotes them).
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "vvrt/engine/render/view.h"
#include "vvrt/engine/scene/scene_shapes.h"
#include "vvrt/engine/scene/teaching_scene.h"
#include "vvrt/engine/session/teaching_session.h"
#include "vvrt/raycast/procedural.h"

namespace {

using namespace vvrt;

// Every sample drawn, the transparent ones as ghosts too (by default a dense screen leaves them
// out), so the BVH holds a sphere per sample.
engine::TeachingSceneOptions options() {
  engine::TeachingSceneOptions o;
  o.maxGhostRays = 1 << 30;
  return o;
}

// A traced screen of side² rays through the builtin sphere, with the step chosen for about
// `samples` samples in all.
struct Fixture {
  Scene scene;
  std::unique_ptr<engine::TeachingSession> session;
  engine::GeometryList list;
  std::size_t samples = 0;
};

Fixture& fixture(std::int64_t samples) {
  static std::map<std::int64_t, std::unique_ptr<Fixture>> cache;
  auto& slot = cache[samples];
  if (slot) return *slot;
  slot = std::make_unique<Fixture>();
  Fixture& f = *slot;
  const int side = samples >= 1000000 ? 64 : samples >= 100000 ? 32 : 10;  // 64: the screen's limit
  f.scene.volume.source = "builtin:sphere";
  f.scene.virtualScreen.width = f.scene.virtualScreen.height = side;
  const auto volume = std::make_shared<const Volume>(makeBuiltinVolume("sphere", glm::ivec3(64)));
  // The observer's rays cross the 64-voxel box for ~21 voxels on average (measured).
  f.scene.render.stepVoxels = float(21.0 * double(side) * double(side) / double(samples));
  f.scene.render.earlyTermination = false;
  f.session = std::make_unique<engine::TeachingSession>(f.scene, volume);
  const std::vector<RayRecord>& rays = f.session->records();
  for (const RayRecord& r : rays) f.samples += r.samples.size();
  const engine::TeachingSceneInput input{f.session->scene(), f.session->volume().worldExtent(), rays};
  f.list = engine::buildTeachingScene(input, options());
  return f;
}

engine::View viewOf(const Scene& scene) {
  const Camera& c = scene.camera;
  return engine::pinholeView(c.eye, c.target, c.up, c.fovDegrees, glm::ivec2(1280, 800));
}

void BM_Pick(benchmark::State& state) {
  Fixture& f = fixture(state.range(0));
  engine::SceneShapes shapes;
  shapes.build(f.list, nullptr, viewOf(f.scene));
  // Picks from the observer's side towards points inside the volume's box.
  std::mt19937 random(7);
  std::uniform_real_distribution<float> u(-0.45f, 0.45f);
  const glm::vec3 from(2.5f, 0.8f, 0.3f);
  std::vector<glm::vec3> directions(256);
  for (glm::vec3& d : directions) d = glm::normalize(glm::vec3(u(random), u(random), u(random)) - from);
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const engine::ScenePick p = shapes.pick(from, directions[i++ % directions.size()], f.scene.virtualScreen.width);
    hits += p.kind != engine::PickKind::Nothing ? 1 : 0;
    benchmark::DoNotOptimize(p);
  }
  state.counters["samples"] = double(f.samples);
  state.counters["spheres"] = double(f.list.spheres.size());
  state.counters["shapes"] = double(shapes.shapeCount());
  state.counters["hit_fraction"] = double(hits) / double(std::max<std::size_t>(1, i));
}
BENCHMARK(BM_Pick)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMicrosecond);

void BM_Rebuild(benchmark::State& state) {
  Fixture& f = fixture(state.range(0));
  engine::SceneShapes shapes;
  const engine::TeachingSceneInput input{f.session->scene(), f.session->volume().worldExtent(), f.session->records()};
  double bvhMs = 0;
  for (auto _ : state) {
    const engine::GeometryList list = engine::buildTeachingScene(input, options());
    shapes.build(list, nullptr, viewOf(f.scene));
    bvhMs += shapes.buildMs();
  }
  state.counters["samples"] = double(f.samples);
  state.counters["spheres"] = double(f.list.spheres.size());
  state.counters["shapes"] = double(shapes.shapeCount());
  state.counters["build_ms"] = bvhMs / double(state.iterations());
}
BENCHMARK(BM_Rebuild)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
