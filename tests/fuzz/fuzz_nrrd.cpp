// libFuzzer target for the NRRD loader. The input is written as in.nrrd (an attached header and
// its data); the bytes after its first empty line are also written as in.data, so that a
// mutated "data file: in.data" line exercises the detached-header path with real data.
// A reproducer goes to tests/data/corpus/nrrd/ as NAME.nrrd.
#include <cstdint>
#include <string>
#include <string_view>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"
#include "vvrt/tests/fuzz/fuzz_scratch.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t blank = input.find("\n\n");
  vvrt::fuzz::put("fuzz_nrrd", "in.data",
                  blank == std::string_view::npos ? std::string_view() : input.substr(blank + 2));
  const std::string path = vvrt::fuzz::put("fuzz_nrrd", "in.nrrd", input);
  try {
    (void)vvrt::loadVolume(path);
  } catch (const vvrt::InputError&) {
    // Expected for bad input; anything else escapes and libFuzzer reports it.
  }
  return 0;
}
