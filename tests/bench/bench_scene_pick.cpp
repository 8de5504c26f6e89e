// Picking through Embree (issue 14 item 5): the teaching scene's geometry (buildTeachingScene of
// a traced virtual screen) in one SceneShapes BVH, as LiveScene::pick holds it. Figures:
//   BM_Pick/samples:N/fast:F:     one pick query (LiveScene::pick's path) at ~10^4, 10^5, 10^6
//                                 samples, the BVH built Medium (F = 0) or Fast (1, the pick's);
//   BM_Rebuild/samples:N/fast:F:  what a changed virtual screen costs the query: the geometry list
//                                 built from the traced rays (list_ms) and the BVH over it
//                                 (build_ms, of which Embree's commit bvh_ms), wall and the
//                                 process's CPU (the trace itself is the session's, timed by
//                                 bench_inner_loop).
// Prints figures; asserts nothing about time (docs/performance.md quotes them).
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <time.h>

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

// The BVH's build: the second argument 0 for Medium (the CPU view's), 1 for Fast (the pick's,
// LiveScene::pickShapes).
engine::SceneShapesOptions buildOptions(const benchmark::State& state) {
  engine::SceneShapesOptions o;
  o.build = state.range(1) != 0 ? ShapeBuild::Fast : ShapeBuild::Medium;
  return o;
}

void BM_Pick(benchmark::State& state) {
  Fixture& f = fixture(state.range(0));
  engine::SceneShapes shapes;
  shapes.build(f.list, nullptr, viewOf(f.scene), {}, buildOptions(state));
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
BENCHMARK(BM_Pick)
    ->ArgsProduct({{10000, 100000, 1000000}, {0, 1}})
    ->ArgNames({"samples", "fast"})
    ->Unit(benchmark::kMicrosecond);

// The process's CPU time (every thread: Embree builds on its own workers), milliseconds.
double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

void BM_Rebuild(benchmark::State& state) {
  Fixture& f = fixture(state.range(0));
  engine::SceneShapes shapes;
  const engine::TeachingSceneInput input{f.session->scene(), f.session->volume().worldExtent(), f.session->records()};
  double listMs = 0, buildMs = 0, bvhMs = 0, cpuMs = 0;
  for (auto _ : state) {
    const double cpu0 = processCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    const engine::GeometryList list = engine::buildTeachingScene(input, options());
    listMs += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    shapes.build(list, nullptr, viewOf(f.scene), {}, buildOptions(state));
    cpuMs += processCpuMs() - cpu0;
    buildMs += shapes.buildMs();
    bvhMs += shapes.shapes().buildMs();
  }
  const double n = double(state.iterations());
  state.counters["samples"] = double(f.samples);
  state.counters["spheres"] = double(f.list.spheres.size());
  state.counters["shapes"] = double(shapes.shapeCount());
  state.counters["list_ms"] = listMs / n;        // buildTeachingScene: the geometry list from the rays
  state.counters["build_ms"] = buildMs / n;      // SceneShapes::build: conversion and BVH
  state.counters["bvh_ms"] = bvhMs / n;          // of which Embree's commit (the BVH build)
  state.counters["process_cpu_ms"] = cpuMs / n;  // CPU of every thread (Embree's workers too)
}
BENCHMARK(BM_Rebuild)
    ->ArgsProduct({{100000, 1000000}, {0, 1}})
    ->ArgNames({"samples", "fast"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
