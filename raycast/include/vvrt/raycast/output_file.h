// Output files (PNG, stats, scenes, traces), replaced the way careful command-line tools do it
// (docs/limits.md, "Output files"):
//  - only a regular file, or nothing, is ever replaced: a directory, FIFO, device node or socket
//    at the path is refused (as root, `--out /dev/null` must not destroy the device node);
//  - a symbolic link at the path is refused rather than followed or replaced, because following
//    it is how a planted link makes a root process overwrite another file;
//  - the new content goes to a temporary file beside the path, renamed over it when complete;
//    a replaced file keeps its mode (and, for root, its owner);
//  - the temporary file is removed on error and on SIGINT, SIGTERM and SIGHUP (where the
//    program left those at their default, fatal disposition);
//  - every error names the path and the operating system's reason (strerror).
#pragma once

#include <functional>
#include <string>
#include <string_view>

namespace vvrt {

// Throws InputError unless `path` can be written as above: it is absent or a regular file, and
// its folder exists and is writable. `what` names it in the message (a flag such as "--out").
// Call it for every output before the work starts; the writers check again.
void checkOutputPath(const std::string& path, const std::string& what);

// Whether two output paths name the same file (the same path after normalisation, or the same
// existing file through another name).
bool sameOutputFile(const std::string& a, const std::string& b);

// Writes `contents` to `path` as described above; throws InputError naming the path and errno.
void replaceFile(const std::string& path, const std::string& contents);

// The same for output too large to hold in memory (a trace): `produce` writes it piece by piece
// through the sink; an exception from either leaves the old file untouched and no temp file.
using ByteSink = std::function<void(std::string_view)>;
void replaceFileStreaming(const std::string& path, const std::function<void(const ByteSink&)>& produce);

}  // namespace vvrt
