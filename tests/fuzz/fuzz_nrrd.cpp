// libFuzzer target for the NRRD loader. The input is in.nrrd (an attached header and its data);
// the bytes after its first empty line are also offered as in.data, so that a mutated
// "data file: in.data" line exercises the detached-header path with real data. Both files are
// held in memory (loadVolumeFromMemory): a "data file" naming anything else is "no such file",
// and nothing is written or read on disk per input.
// A reproducer goes to tests/data/corpus/nrrd/ as NAME.nrrd.
#include <cstdint>
#include <string>
#include <string_view>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t blank = input.find("\n\n");
  const vvrt::MemoryFiles files{
      {"/fuzz/in.nrrd", input},
      {"/fuzz/in.data", blank == std::string_view::npos ? std::string_view() : input.substr(blank + 2)}};
  try {
    (void)vvrt::loadVolumeFromMemory("/fuzz/in.nrrd", files);
  } catch (const vvrt::InputError&) {
    // Expected for bad input; anything else escapes and libFuzzer reports it.
  }
  return 0;
}
