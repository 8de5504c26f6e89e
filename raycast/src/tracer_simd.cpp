// Which copy of the march a tracer runs: the build's baseline one always exists; the x86-64-v3
// one (AVX2 gathers, BMI, ...; tracer.cpp compiled with -march=x86-64-v3) runs only where the
// CPU has every feature of that level, so a PC without AVX2 takes the baseline copy instead of
// stopping on an illegal instruction. VVRT_SIMD=baseline forces the baseline copy.
#include <cstdlib>
#include <string>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/tracer.h"
#include "vvrt/raycast/tracer_march.h"

namespace vvrt {

namespace {

bool cpuRunsX86_64V3() {
#if defined(VVRT_SIMD_X86_64_V3)
#if defined(__clang__)
  // Clang before 19 knows no level names: the features -march=x86-64-v3 enables beyond v2.
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
         __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("f16c") && __builtin_cpu_supports("movbe") &&
         __builtin_cpu_supports("popcnt") && __builtin_cpu_supports("sse4.2");
#else
  // GCC's check includes the OS's support for the AVX registers (XSAVE/XGETBV).
  return __builtin_cpu_supports("x86-64-v3");
#endif
#else
  return false;
#endif
}

SimdPath chooseFromEnvironment() {
  const char* value = std::getenv("VVRT_SIMD");
  const std::string v = value ? value : "";
  const SimdPath fastest = simdPathSupported(SimdPath::X86_64_V3) ? SimdPath::X86_64_V3 : SimdPath::Baseline;
  if (v.empty() || v == "auto") return fastest;
  if (v == toString(SimdPath::Baseline)) return SimdPath::Baseline;
  if (v == toString(SimdPath::X86_64_V3)) {
    if (!simdPathSupported(SimdPath::X86_64_V3)) {
      throw InputError("VVRT_SIMD=x86-64-v3: this CPU or build cannot run it (use baseline or auto)");
    }
    return SimdPath::X86_64_V3;
  }
  throw InputError("VVRT_SIMD=" + v + ": expected baseline, x86-64-v3 or auto");
}

}  // namespace

const char* toString(SimdPath path) {
  switch (path) {
    case SimdPath::Baseline: return "baseline";
    case SimdPath::X86_64_V3: return "x86-64-v3";
  }
  return "?";
}

bool simdPathSupported(SimdPath path) {
  if (path == SimdPath::Baseline) return true;
  static const bool v3 = cpuRunsX86_64V3();
  return v3;
}

SimdPath defaultSimdPath() {
  // Read once: the environment is not expected to change while a program runs, and the choice
  // (or the error for a bad value) is the same for every tracer.
  static const SimdPath chosen = chooseFromEnvironment();
  return chosen;
}

const MarchPath* marchPathFor(SimdPath path) {
  switch (path) {
    case SimdPath::Baseline: return &marchPathOf<simd_baseline::Isa>();
    case SimdPath::X86_64_V3:
#if defined(VVRT_SIMD_X86_64_V3)
      return &marchPathOf<simd_x86_64_v3::Isa>();
#else
      return nullptr;
#endif
  }
  return nullptr;
}

}  // namespace vvrt
