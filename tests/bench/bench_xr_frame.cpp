// The headset mode's frame cost against the project's OpenXR test runtime (no headset needed; a
// private Xvfb when DISPLAY is unset). Prints figures, asserts nothing.
//   BM_XrLoopWithoutRendering   one frame of the XR loop itself — events, xrWaitFrame,
//                               xrBeginFrame, xrSyncActions + both hands' states and poses, the
//                               interactions, xrLocateViews, each eye's acquire/wait/release and
//                               xrEndFrame with the projection layer — with an empty render
//   BM_XrWholeFrame/1024        the whole window frame in headset mode at 1024² per eye: both
//                               eyes rendered through the engine and submitted, the mirror drawn
//                               (median over the run, as `vvrt --xr --frames N` reports it)
// Run: build/<dir>/tests/bench/bench_xr_frame  (the test runtime is used unless XR_RUNTIME_JSON
// is set; VVRT_XR_SCRIPT / VVRT_XR_DUMP_DIR are the runtime's own variables).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include "vvrt/engine/desktop/desktop_app.h"
#include "vvrt/engine/gl/glfw_context.h"
#include "vvrt/engine/session/live_scene.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/tests/engine/xvfb_server.h"
#include "vvrt/xr/headset.h"
#include "vvrt/xr/interaction.h"
#include "vvrt/xr/xr_extension.h"

namespace {

using namespace vvrt;

// Display, runtime and a script with `size`² eyes and both hands tracked (Touch), once per run.
struct Environment {
  test::XvfbServer xvfb;
  bool ok = false;
  std::string error;
  explicit Environment() {
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0') {
      if (!xvfb.start(error)) return;
      setenv("DISPLAY", xvfb.display().c_str(), 1);
    }
#ifdef VVRT_XR_TEST_RUNTIME_JSON
    setenv("XR_RUNTIME_JSON", VVRT_XR_TEST_RUNTIME_JSON, 0);
#endif
    if (!std::getenv("XR_RUNTIME_JSON")) {
      error = "XR_RUNTIME_JSON is not set and the test runtime is not built";
      return;
    }
    ok = true;
  }
  static void script(int size) {
    using nlohmann::json;
    auto hand = [](float x) {
      const json p{{"position", {x, 1.2, -0.3}}, {"orientation", {0, 0, 0, 1}}};
      return json{{"grip", p}, {"aim", p}, {"squeeze", 0.0}};
    };
    const json s{{"view", {{"size", {size, size}}}},
                 {"interaction_profile", "/interaction_profiles/oculus/touch_controller"},
                 {"keyframes",
                  {{{"frame", 0},
                    {"head", {{"position", {0, 1.6, 0}}, {"orientation", {0, 0, 0, 1}}}},
                    {"left", hand(-0.2f)},
                    {"right", hand(0.2f)}}}}};
    const std::string path = (std::filesystem::temp_directory_path() / "vvrt-bench-xr-script.json").string();
    std::ofstream(path) << s.dump();
    setenv("VVRT_XR_SCRIPT", path.c_str(), 1);
    unsetenv("VVRT_XR_DUMP_DIR");  // no PNG per eye: the runtime's dump would dominate
  }
};
Environment& environment() {
  static Environment e;
  return e;
}

Scene benchScene() {
  Scene scene;
  scene.volume.source = "builtin:marschner-lobb";
  scene.volume.builtinDims = glm::ivec3(64);
  return scene;
}

void BM_XrLoopWithoutRendering(benchmark::State& state) {
  Environment& env = environment();
  if (!env.ok) return state.SkipWithError(env.error.c_str());
  Environment::script(256);
  gl::ContextOptions co;
  co.kind = gl::ContextKind::Glfw;
  co.size = {64, 64};
  co.visible = false;
  std::string error;
  auto window = gl::GlfwContext::create(co, error);
  if (!window) return state.SkipWithError(error.c_str());
  const Scene scene = benchScene();
  engine::LiveScene live(scene, std::make_shared<const Volume>(makeBuiltinVolume("marschner-lobb", glm::ivec3(32))));
  try {
    xr::StartProblem problem;
    auto headset = xr::Headset::createInstance({}, problem);
    if (!headset->findSystem()) return state.SkipWithError("no headset");
    gl::GlxHandles glx;
    if (!window->glxHandles(glx, error)) return state.SkipWithError(error.c_str());
    headset->createSession(glx, window->info().major * 100 + window->info().minor * 10);
    for (int i = 0; i < 100 && !headset->running(); ++i) headset->pollEvents();
    xr::Interaction interaction;
    auto frame = [&] {
      headset->pollEvents();
      if (!headset->beginFrame()) return;
      interaction.update(headset->readControllers(), 1.0 / 90, live);
      headset->endFrame([](const xr::EyeImage&) {});
    };
    for (int i = 0; i < 10; ++i) frame();  // past the first frames' state changes
    for (auto _ : state) frame();
    state.counters["frames_submitted"] = double(headset->framesSubmitted());
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}
BENCHMARK(BM_XrLoopWithoutRendering)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_XrWholeFrame(benchmark::State& state) {
  Environment& env = environment();
  if (!env.ok) return state.SkipWithError(env.error.c_str());
  const int size = int(state.range(0));
  Environment::script(size);
  const Scene scene = benchScene();
  auto volume = std::make_shared<const Volume>(makeBuiltinVolume("marschner-lobb", glm::ivec3(64)));
  for (auto _ : state) {
    engine::DesktopOptions options;
    options.frames = 12;
    options.windowSize = {640, 400};
    xr::XrExtension headset;
    const engine::DesktopResult r = engine::runDesktop(scene, volume, options, {&headset});
    if (!r.opened || !headset.status().everRan) return state.SkipWithError("the headset did not run");
    // The loop's own median (the first frames compile shaders; the median skips them).
    state.SetIterationTime(r.medianFrameMs / 1000.0);
    state.counters["median_frame_ms"] = r.medianFrameMs;
    state.counters["frames_submitted"] = double(headset.status().framesSubmitted);
  }
}
BENCHMARK(BM_XrWholeFrame)->Arg(1024)->Arg(256)->UseManualTime()->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
