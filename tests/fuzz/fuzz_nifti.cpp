// libFuzzer target for the NIfTI-1 loader: an input that starts with the gzip magic (1f 8b) is
// loaded as in.nii.gz, any other as in.nii, so the one corpus reaches both the plain and the
// compressed path (the extension is what picks the decompression). The file is held in memory
// (loadVolumeFromMemory): nothing is written or read on disk per input.
// A reproducer goes to tests/data/corpus/nifti/ as NAME.nii or NAME.nii.gz.
#include <cstdint>
#include <string>
#include <string_view>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool gzip = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  const std::string path = gzip ? "/fuzz/in.nii.gz" : "/fuzz/in.nii";
  const vvrt::MemoryFiles files{{path, std::string_view(reinterpret_cast<const char*>(data), size)}};
  try {
    (void)vvrt::loadVolumeFromMemory(path, files);
  } catch (const vvrt::InputError&) {
    // Expected for bad input; anything else escapes and libFuzzer reports it.
  }
  return 0;
}
