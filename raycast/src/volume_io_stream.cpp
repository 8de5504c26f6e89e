// The byte sources of every loader: a checked regular file (InputFile) and a stream over it from
// an offset, plain, gzip/zlib inflated or bzip2 decompressed, with byte and line skipping
// (ByteStream). Corrupt or
// short compressed data is reported here; what the bytes mean is volume_io_common's.
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>
#include <system_error>

#include <bzlib.h>
#include <zlib.h>

#include "volume_io_common.h"
#include "vvrt/raycast/error.h"

namespace vvrt::io {

namespace {
thread_local const MemoryFiles* t_memoryFiles = nullptr;

const std::string_view* memoryFile(const std::string& path) {
  auto it = t_memoryFiles->find(path);
  return it == t_memoryFiles->end() ? nullptr : &it->second;
}
}  // namespace

MemoryFileScope::MemoryFileScope(const MemoryFiles& files) : previous_(t_memoryFiles) { t_memoryFiles = &files; }
MemoryFileScope::~MemoryFileScope() { t_memoryFiles = previous_; }
const MemoryFiles* memoryFiles() { return t_memoryFiles; }

bool fileExists(const std::string& path) {
  if (t_memoryFiles != nullptr) return memoryFile(path) != nullptr;
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

bool isFolder(const std::string& path) {
  if (t_memoryFiles != nullptr) {
    const std::string prefix = path.ends_with('/') ? path : path + "/";
    auto it = t_memoryFiles->lower_bound(prefix);
    return it != t_memoryFiles->end() && it->first.starts_with(prefix);
  }
  std::error_code ec;
  return std::filesystem::is_directory(path, ec);
}

std::vector<std::string> filesInFolder(const std::string& folder, std::size_t limit) {
  std::vector<std::string> out;
  const std::string base = folder.ends_with('/') ? folder.substr(0, folder.size() - 1) : folder;
  const auto tooMany = [&] {
    fail(folder, "holds more than " + std::to_string(limit) + " files; a volume's slices are fewer (docs/formats.md)");
  };
  if (t_memoryFiles != nullptr) {
    const std::string prefix = base + "/";
    for (auto it = t_memoryFiles->lower_bound(prefix); it != t_memoryFiles->end() && it->first.starts_with(prefix);
         ++it) {
      if (it->first.find('/', prefix.size()) != std::string::npos) continue;  // below, not in
      if (out.size() == limit) tooMany();
      out.push_back(it->first);
    }
    return out;
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::directory_iterator it(folder, ec), end;
  if (ec) fail(folder, "cannot list the folder: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) fail(folder, "cannot list the folder: " + ec.message());
    std::error_code fileEc;
    if (!it->is_regular_file(fileEc)) continue;  // sub-folders, sockets, broken links
    if (out.size() == limit) tooMany();
    out.push_back(base + "/" + it->path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string readWholeFile(const std::string& path, const std::string& name, std::uint64_t limit) {
  InputFile file(path, name);
  if (file.size() > limit) {
    fail(name, "is " + std::to_string(file.size()) + " bytes, more than the " + std::to_string(limit) +
                   " a file of this kind may have");
  }
  std::string bytes(static_cast<std::size_t>(file.size()), '\0');
  bytes.resize(file.read(bytes.data(), bytes.size()));
  return bytes;
}

std::uint64_t checkReadableFile(const std::string& path, const std::string& name) {
  if (t_memoryFiles != nullptr) {
    const std::string_view* bytes = memoryFile(path);
    if (bytes == nullptr) fail(name, "no such file");
    return bytes->size();
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory) {
      fail(name, "cannot access: " + ec.message());
    }
    fail(name, "no such file");
  }
  if (fs::is_directory(st)) fail(name, "is a directory, not a volume file");
  if (!fs::is_regular_file(st)) fail(name, "is not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) fail(name, "cannot read its size: " + ec.message());
  return size;
}

// ---------------------------------------------------------------------------------------------
// InputFile

InputFile::InputFile(const std::string& path, const std::string& name) : name_(name) {
  size_ = checkReadableFile(path, name);
  if (t_memoryFiles != nullptr) {
    memory_ = memoryFile(path)->data();
    return;
  }
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) fail(name, std::string("cannot open: ") + std::strerror(errno));
  // The size and time of what was opened (the path may have changed since it was checked).
  struct stat st {};
  if (::fstat(fileno(file_), &st) == 0) {
    size_ = static_cast<std::uint64_t>(st.st_size);
    mtimeNs_ = std::int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  }
}

std::string InputFile::changedSinceOpen() const {
  if (file_ == nullptr) return {};  // in memory: the caller's bytes do not change under a load
  struct stat st {};
  if (::fstat(fileno(file_), &st) != 0) return std::string("it cannot be examined any more: ") + std::strerror(errno);
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size != size_)
    return "it had " + std::to_string(size_) + " bytes when opened and has " + std::to_string(size) + " now";
  if (std::int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec != mtimeNs_)
    return "it was modified while being read";
  return {};
}

InputFile::~InputFile() {
  if (file_ != nullptr) std::fclose(file_);
}

void InputFile::seek(std::uint64_t offset) {
  if (file_ == nullptr) {
    memoryPos_ = std::min(offset, size_);
    return;
  }
  if (offset > static_cast<std::uint64_t>(std::numeric_limits<off_t>::max()) ||
      fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0) {
    fail(name_, "cannot seek to byte " + std::to_string(offset));
  }
}

std::size_t InputFile::read(void* dst, std::size_t n) {
  if (file_ == nullptr) {
    const auto got = static_cast<std::size_t>(std::min<std::uint64_t>(n, size_ - memoryPos_));
    if (got > 0) std::memcpy(dst, memory_ + memoryPos_, got);
    memoryPos_ += got;
    return got;
  }
  const std::size_t got = std::fread(dst, 1, n, file_);
  if (got < n && std::ferror(file_)) fail(name_, std::string("read error: ") + std::strerror(errno));
  return got;
}

// ---------------------------------------------------------------------------------------------
// ByteStream

struct ByteStream::Inflater {
  z_stream zs{};
  std::vector<unsigned char> input = std::vector<unsigned char>(std::size_t(1) << 16);
  bool streamEnded = false;  // the current gzip member is complete
  bool inputEnded = false;   // nothing more in the file
};

struct ByteStream::Bunzipper {
  bz_stream bz{};
  std::vector<char> input = std::vector<char>(std::size_t(1) << 16);
  bool streamEnded = false;  // the current bzip2 stream is complete
  bool inputEnded = false;
};

ByteStream::ByteStream(InputFile& file, std::uint64_t offset, Compression compression, std::string name)
    : file_(file), gzip_(compression == Compression::Gzip), name_(std::move(name)) {
  file_.seek(offset);
  if (compression == Compression::Bzip2) {
    bunzipper_ = new Bunzipper;
    if (BZ2_bzDecompressInit(&bunzipper_->bz, 0, 0) != BZ_OK) {
      delete bunzipper_;
      bunzipper_ = nullptr;
      fail(name_, "cannot initialise bzip2");
    }
  }
  if (gzip_) {
    inflater_ = new Inflater;
    // 15 + 32: a 32 KiB window with automatic gzip / zlib header detection.
    if (inflateInit2(&inflater_->zs, 15 + 32) != Z_OK) {
      delete inflater_;
      inflater_ = nullptr;
      fail(name_, "cannot initialise zlib");
    }
  }
}

ByteStream::~ByteStream() {
  if (inflater_ != nullptr) {
    inflateEnd(&inflater_->zs);
    delete inflater_;
  }
  if (bunzipper_ != nullptr) {
    BZ2_bzDecompressEnd(&bunzipper_->bz);
    delete bunzipper_;
  }
}

std::size_t ByteStream::bunzipSome(std::byte* dst, std::size_t n) {
  Bunzipper& f = *bunzipper_;
  bz_stream& bz = f.bz;
  auto refill = [&] {
    if (bz.avail_in > 0 || f.inputEnded) return;
    const std::size_t got = file_.read(f.input.data(), f.input.size());
    if (got == 0) f.inputEnded = true;
    bz.next_in = f.input.data();
    bz.avail_in = static_cast<unsigned>(got);
  };
  auto corrupt = [&](int ret) {
    fail(name_, std::string("corrupt bzip2 data (") +
                    (ret == BZ_DATA_ERROR_MAGIC ? "not bzip2: no 'BZh' signature"
                     : ret == BZ_MEM_ERROR      ? "out of memory"
                                                : "damaged block") +
                    ")");
  };
  std::size_t produced = 0;
  while (produced < n) {
    if (f.streamEnded) {
      // Concatenated streams (as pbzip2 writes) continue the data; anything else is ignored.
      refill();
      if (bz.avail_in == 0 || bz.next_in[0] != 'B') break;
      // A fresh decoder for the next stream, fed the input already read.
      char* const nextIn = bz.next_in;
      const unsigned availIn = bz.avail_in;
      BZ2_bzDecompressEnd(&bz);
      bz = bz_stream{};
      const int init = BZ2_bzDecompressInit(&bz, 0, 0);
      if (init != BZ_OK) corrupt(init);
      bz.next_in = nextIn;
      bz.avail_in = availIn;
      f.streamEnded = false;
    }
    refill();
    if (bz.avail_in == 0) break;  // the compressed data ended early: the caller reports it
    const std::size_t want = std::min<std::size_t>(n - produced, std::size_t(1) << 30);
    bz.next_out = reinterpret_cast<char*>(dst + produced);
    bz.avail_out = static_cast<unsigned>(want);
    const unsigned inBefore = bz.avail_in;
    const int ret = BZ2_bzDecompress(&bz);
    const std::size_t out = want - bz.avail_out;
    produced += out;
    if (ret == BZ_STREAM_END) {
      f.streamEnded = true;
    } else if (ret != BZ_OK) {
      corrupt(ret);
    } else if (out == 0 && bz.avail_in == inBefore && bz.avail_in > 0) {
      corrupt(BZ_DATA_ERROR);  // no progress with input at hand
    }
  }
  return produced;
}

std::size_t ByteStream::inflateSome(std::byte* dst, std::size_t n) {
  Inflater& f = *inflater_;
  z_stream& zs = f.zs;
  auto refill = [&] {
    if (zs.avail_in > 0 || f.inputEnded) return;
    const std::size_t got = file_.read(f.input.data(), f.input.size());
    if (got == 0) f.inputEnded = true;
    zs.next_in = f.input.data();
    zs.avail_in = static_cast<uInt>(got);
  };
  std::size_t produced = 0;
  while (produced < n) {
    if (f.streamEnded) {
      // Concatenated gzip members continue the data; anything else after the end is ignored.
      refill();
      if (zs.avail_in == 0 || zs.next_in[0] != 0x1f) break;
      if (inflateReset(&zs) != Z_OK) fail(name_, "corrupt gzip data (cannot restart after a member)");
      f.streamEnded = false;
    }
    refill();
    if (zs.avail_in == 0) break;  // the compressed data ended early: the caller reports it
    const std::size_t want = std::min<std::size_t>(n - produced, std::size_t(1) << 30);
    zs.next_out = reinterpret_cast<Bytef*>(dst + produced);
    zs.avail_out = static_cast<uInt>(want);
    const uInt inBefore = zs.avail_in;
    const int ret = inflate(&zs, Z_NO_FLUSH);
    const std::size_t out = want - zs.avail_out;
    produced += out;
    if (ret == Z_STREAM_END) {
      f.streamEnded = true;
    } else if (ret == Z_BUF_ERROR) {
      // No progress possible with the input at hand: only legitimate when it was all used.
      if (zs.avail_in > 0 && out == 0 && zs.avail_in == inBefore) fail(name_, "corrupt gzip data");
    } else if (ret != Z_OK) {
      fail(name_, std::string("corrupt gzip data (") +
                      (zs.msg != nullptr ? zs.msg : "zlib error " + std::to_string(ret)) + ")");
    }
  }
  return produced;
}

std::size_t ByteStream::readSome(std::byte* dst, std::size_t n) {
  if (bunzipper_ != nullptr) return bunzipSome(dst, n);
  return gzip_ ? inflateSome(dst, n) : file_.read(dst, n);
}

std::size_t ByteStream::read(std::byte* dst, std::size_t n) {
  std::size_t done = 0;
  if (pendingPos_ < pending_.size()) {
    done = std::min(n, pending_.size() - pendingPos_);
    std::memcpy(dst, pending_.data() + pendingPos_, done);
    pendingPos_ += done;
  }
  while (done < n) {
    const std::size_t got = readSome(dst + done, n - done);
    if (got == 0) break;
    done += got;
  }
  return done;
}

std::uint64_t ByteStream::skip(std::uint64_t n) {
  std::vector<std::byte> scratch(std::size_t(1) << 16);
  std::uint64_t skipped = 0;
  while (skipped < n) {
    const auto want = static_cast<std::size_t>(std::min<std::uint64_t>(n - skipped, scratch.size()));
    const std::size_t got = read(scratch.data(), want);
    skipped += got;
    if (got < want) break;
  }
  return skipped;
}

std::optional<std::uint64_t> ByteStream::skipLines(std::uint64_t n) {
  std::uint64_t consumed = 0, lines = 0;
  std::vector<std::byte> chunk(std::size_t(1) << 16);
  while (lines < n) {
    const std::size_t got = read(chunk.data(), chunk.size());
    if (got == 0) return std::nullopt;
    std::size_t i = 0;
    for (; i < got && lines < n; ++i) {
      if (chunk[i] == std::byte{'\n'}) ++lines;
    }
    consumed += i;
    if (lines == n) {
      // Keep what was read past the last line for the next read().
      pending_.assign(chunk.begin() + static_cast<std::ptrdiff_t>(i), chunk.begin() + static_cast<std::ptrdiff_t>(got));
      pendingPos_ = 0;
    }
  }
  return consumed;
}

}  // namespace vvrt::io
