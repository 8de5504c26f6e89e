// Under AddressSanitizer, points LeakSanitizer at tests/support/lsan.supp (Mesa's own leaks)
// so that the GL tests pass in the debug-asan build without an LSAN_OPTIONS set by hand.
// Include it in exactly one file of a test program.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define VVRT_TEST_HAS_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VVRT_TEST_HAS_ASAN 1
#endif
#endif

#if defined(VVRT_TEST_HAS_ASAN) && defined(VVRT_SOURCE_DIR)
#include <dlfcn.h>

extern "C" const char* __lsan_default_options() { return "suppressions=" VVRT_SOURCE_DIR "/tests/support/lsan.supp"; }

// GLX loads Mesa's DRI driver with dlopen and unloads it before LeakSanitizer reports, which
// leaves the driver's leaks with frames no suppression can name. Loading it first with
// RTLD_NODELETE keeps it mapped to the end, so `leak:swrast_dri.so` matches.
namespace vvrt_test_lsan {
inline const bool kDriverPinned = [] {
  for (const char* path :
       {"/usr/lib/x86_64-linux-gnu/dri/swrast_dri.so", "/usr/lib/aarch64-linux-gnu/dri/swrast_dri.so"}) {
    if (dlopen(path, RTLD_NOW | RTLD_GLOBAL | RTLD_NODELETE)) return true;
  }
  return false;
}();
}  // namespace vvrt_test_lsan
#endif
