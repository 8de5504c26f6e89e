// The tracer's inner loop on one core: samples per second by compositing method (with and without
// lighting) and stored voxel type, on a 128³ head phantom. Owns the fixture (the phantom converted
// to each type, a fixed bundle of rays); times Tracer::cast only, so no threads, tiles or image.
// Prints figures; asserts nothing about time.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "vvrt/raycast/gradient_table.h"
#include "vvrt/raycast/procedural.h"
#include "vvrt/raycast/render_settings.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/raycast/transfer_function.h"
#include "vvrt/raycast/volume.h"

namespace {

using vvrt::Compositing;
using vvrt::DType;

constexpr int kVolumeSize = 128;
constexpr int kRaysPerSide = 48;  // 2304 rays per iteration, all through the volume's footprint

// The builtin head phantom (uint16) re-stored in `type`, with the same densities up to rounding.
// int16 and float32 get a CT-like value range, so their density map is not the identity.
const vvrt::Volume& phantom(DType type) {
  static std::map<DType, std::unique_ptr<vvrt::Volume>> cache;
  auto& slot = cache[type];
  if (!slot) {
    const vvrt::Volume source = vvrt::makeBuiltinVolume("head-phantom", glm::ivec3(kVolumeSize));
    auto v = std::make_unique<vvrt::Volume>(source.dims(), type);
    if (type == DType::Int16) v->setValueRange(-1000.0f, 3000.0f);
    if (type == DType::Float32) v->setValueRange(-0.5f, 1.5f);
    const glm::ivec3 n = source.dims();
    for (int z = 0; z < n.z; ++z)
      for (int y = 0; y < n.y; ++y)
        for (int x = 0; x < n.x; ++x) v->setDensity(x, y, z, source.density(x, y, z));
    slot = std::move(v);
  }
  return *slot;
}

// Rays of a small pinhole image framing the volume, the camera of the default scene.
struct RayBundle {
  std::vector<glm::vec3> origins, directions;
};

const RayBundle& rays() {
  static const RayBundle bundle = [] {
    RayBundle b;
    vvrt::Camera camera;
    camera.eye = glm::vec3(1.6f, 1.1f, 1.9f);
    camera.fovDegrees = 22.0f;
    for (int py = 0; py < kRaysPerSide; ++py)
      for (int px = 0; px < kRaysPerSide; ++px) {
        glm::vec3 o, d;
        vvrt::Tracer::pixelRay(camera, kRaysPerSide, kRaysPerSide, px, py, o, d);
        b.origins.push_back(o);
        b.directions.push_back(d);
      }
    return b;
  }();
  return bundle;
}

void innerLoop(benchmark::State& state, Compositing compositing, bool lighting, DType type) {
  const vvrt::Volume& volume = phantom(type);
  vvrt::RenderSettings settings;
  settings.compositing = compositing;
  settings.lighting = lighting;
  settings.stepVoxels = 0.5f;
  settings.earlyTermination = false;  // every ray runs to its end: the loop, not the scene
  settings.isoValue = 0.3f;           // the phantom's skull and brain surfaces
  settings.validate();
  const vvrt::Tracer tracer(volume, vvrt::TransferFunction::preset("phantom"), settings);
  const RayBundle& bundle = rays();

  // One ray first: a lit uint8 tracer builds its gradient table at its first march (timed on its
  // own below), which is not the loop.
  benchmark::DoNotOptimize(tracer.cast(bundle.origins[0], bundle.directions[0]).pixel);
  std::uint64_t samples = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < bundle.origins.size(); ++i) {
      const vvrt::RayValue<float> r = tracer.cast(bundle.origins[i], bundle.directions[i]);
      benchmark::DoNotOptimize(r.pixel);
      samples += std::uint64_t(r.samplesTaken);
    }
  }
  state.counters["samples/s"] = benchmark::Counter(double(samples), benchmark::Counter::kIsRate);
  state.counters["samples/ray"] =
      benchmark::Counter(double(samples) / double(state.iterations()) / double(bundle.origins.size()));
}

// Building the lit march's table of central differences (gradient_table.h) for the uint8 phantom:
// what a lit tracer's first march of a volume pays once.
void gradientTable(benchmark::State& state) {
  const vvrt::Volume& volume = phantom(DType::UInt8);
  for (auto _ : state) {
    const vvrt::GradientTable table(volume);
    benchmark::DoNotOptimize(table.words());
  }
  state.counters["entries/s"] =
      benchmark::Counter(double(vvrt::GradientTable::bytesFor(volume.dims()) / 4) * double(state.iterations()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(gradientTable)->Name("GradientTable/uint8")->Unit(benchmark::kMillisecond);

// Registered by name: method[_lit]/type.
const int kRegistered = [] {
  struct Method {
    const char* name;
    Compositing compositing;
    bool lighting;
  };
  const Method methods[] = {
      {"accumulate", Compositing::Accumulate, false}, {"accumulate_lit", Compositing::Accumulate, true},
      {"average", Compositing::Average, false},       {"maximum", Compositing::Maximum, false},
      {"first", Compositing::First, false},           {"first_lit", Compositing::First, true}};
  const DType types[] = {DType::UInt8, DType::UInt16, DType::Int16, DType::Float32};
  for (const Method& m : methods)
    for (DType t : types) {
      const std::string name = std::string("InnerLoop/") + m.name + "/" + vvrt::toString(t);
      benchmark::RegisterBenchmark(name.c_str(), innerLoop, m.compositing, m.lighting, t)
          ->Unit(benchmark::kMillisecond);
    }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
