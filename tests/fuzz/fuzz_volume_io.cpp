// libFuzzer entry point for the volume loaders (built with VVRT_FUZZ=ON and clang, see
// CMakeLists.txt here). The input is one file; its first bytes pick the format the way the
// files in tests/data/corpus/ begin, so that corpus seeds the fuzzer as it is:
//   "NRRD..."           → in.nrrd (and the bytes after its first empty line as in.data, for a
//                          detached header that names "data file: in.data")
//   1f 8b (gzip)        → in.nii.gz
//   sizeof_hdr = 348    → in.nii (either byte order)
//   '{'                 → a sidecar up to the first NUL byte (in.raw.json) and the raw data after it (in.raw)
//   anything else       → in_4x4x4_uint8.raw
// Any exception other than InputError escapes and libFuzzer reports it as a crash.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>

#include <unistd.h>

#include "vvrt/tests/fuzz/volume_io_test_files.h"
#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("vvrt_fuzz_volume_io_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::string path;
  auto put = [&](const std::string& name, std::string_view bytes) {
    vvrt::testfiles::writeFile(dir / name, bytes);
    return (dir / name).string();
  };
  std::uint32_t sizeofHdr = 0;
  if (size >= 4) std::memcpy(&sizeofHdr, data, 4);
  if (input.starts_with("NRRD")) {
    const std::size_t blank = input.find("\n\n");
    put("in.data", blank == std::string_view::npos ? std::string_view() : input.substr(blank + 2));
    path = put("in.nrrd", input);
  } else if (size >= 2 && data[0] == 0x1f && data[1] == 0x8b) {
    path = put("in.nii.gz", input);
  } else if (sizeofHdr == 348u || sizeofHdr == 0x5c010000u) {
    path = put("in.nii", input);
  } else if (input.starts_with("{")) {
    const std::size_t nul = input.find('\0');
    put("in.raw.json", input.substr(0, nul));
    path = put("in.raw", nul == std::string_view::npos ? std::string_view() : input.substr(nul + 1));
  } else {
    path = put("in_4x4x4_uint8.raw", input);
  }
  try {
    (void)vvrt::loadVolume(path);
  } catch (const vvrt::InputError&) {
    // Expected for bad input.
  }
  return 0;
}
