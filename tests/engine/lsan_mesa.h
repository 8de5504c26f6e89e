// Under AddressSanitizer, points LeakSanitizer at tests/engine/lsan.supp (Mesa's own leaks)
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
extern "C" const char* __lsan_default_options() {
  return "suppressions=" VVRT_SOURCE_DIR "/tests/engine/lsan.supp";
}
#endif
