// Writes what the application submitted (README.md, "Dumps"): one PNG per projection view and a
// line per frame in frames.jsonl, into $VVRT_XR_DUMP_DIR. No OpenXR or GL here: the caller reads
// the pixels back; this file only encodes and writes them so that a reader never sees half a file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vvrt::xrrt {

// $VVRT_XR_DUMP_DIR, or empty when dumps are off.
std::string dumpDirectory();

// Writes RGBA8 pixels (top row first) as an RGB PNG through a temporary file and rename(2).
bool writePngAtomically(const std::string& path, uint32_t width, uint32_t height, const std::vector<uint8_t>& rgba,
                        std::string& error);

// Appends one line (a newline is added) with a single write(2) on an O_APPEND descriptor, so that
// concurrent readers see whole lines only.
bool appendLine(const std::string& path, const std::string& line, std::string& error);

}  // namespace vvrt::xrrt
