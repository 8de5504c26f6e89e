// libFuzzer target for the TIFF loader (libtiff, allocations bounded, through client procs): the input
// is one file, /fuzz/in.tif, read as a multi-page stack (every page a slice); held in
// memory (loadVolumeFromMemory), nothing is written or read on disk per input.
// A reproducer goes to tests/data/corpus/tiff/ as NAME.tif.
#include <cstdint>
#include <string>
#include <string_view>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = "/fuzz/in.tif";
  const vvrt::MemoryFiles files{{path, std::string_view(reinterpret_cast<const char*>(data), size)}};
  try {
    (void)vvrt::loadVolumeFromMemory(path, files);
  } catch (const vvrt::InputError&) {
    // Expected for bad input; anything else escapes and libFuzzer reports it.
  }
  return 0;
}
