// libFuzzer target for the raw loader's JSON sidecar. The input is the sidecar (in.raw.json);
// the data file beside it (in.raw) is a fixed 256 bytes, so the layouts that fit it (4x4x4
// float32, 8x8x4 uint8, 8x4x4 uint16, ...) load and the rest are rejected by the size check:
// the parser is what is fuzzed, with the loader's own checks after it. The data file's name
// carries no layout, so every field comes from the sidecar. Both files are held in memory
// (loadVolumeFromMemory): nothing is written or read on disk per input.
// A reproducer goes to tests/data/corpus/raw/ as NAME.raw.json alone: the replay test loads a
// sidecar without its NAME.raw the way this target does.
#include <cstdint>
#include <string>
#include <string_view>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string voxels(256, '\x3c');
  const vvrt::MemoryFiles files{{"/fuzz/in.raw", voxels},
                                {"/fuzz/in.raw.json", std::string_view(reinterpret_cast<const char*>(data), size)}};
  try {
    (void)vvrt::loadVolumeFromMemory("/fuzz/in.raw", files);
  } catch (const vvrt::InputError&) {
    // Expected for bad input; anything else escapes and libFuzzer reports it.
  }
  return 0;
}
