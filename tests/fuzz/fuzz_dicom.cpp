// libFuzzer target for the DICOM loader (GDCM behind the loader's own element walk): the input
// is one file, /fuzz/in.dcm, alone in its folder, so it is both the file named and the whole
// series; held in memory (loadVolumeFromMemory), nothing is written or read on disk per input.
// A reproducer goes to tests/data/corpus/dicom/ as NAME.dcm.
#include <cstdint>
#include <string>
#include <string_view>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = "/fuzz/in.dcm";
  const vvrt::MemoryFiles files{{path, std::string_view(reinterpret_cast<const char*>(data), size)}};
  try {
    (void)vvrt::loadVolumeFromMemory(path, files);
  } catch (const vvrt::InputError&) {
    // Expected for bad input; anything else escapes and libFuzzer reports it.
  }
  return 0;
}
