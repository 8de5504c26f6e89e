// ctest-labels: unit hostile
// A volume file that changes or vanishes while it loads. The seam is the loader's own progress
// callback, which runs after each 1 MiB chunk of voxels: the test truncates, rewrites, replaces
// or deletes the file there, between the header read and the rest of the data. Each ends in a
// VolumeError that names the file and says it changed (so the window's loader shows a message
// and keeps the previous volume), never a crash, a hang or a volume of mixed versions.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/volume_io.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

namespace fs = std::filesystem;

constexpr int kSide = 128;  // 2 MiB of uint8: two progress calls before the end
constexpr std::size_t kBytes = std::size_t(kSide) * kSide * kSide;

std::string writeRaw(const test::ScratchDir& dir, std::uint8_t value = 7) {
  const std::string path = dir.file("v_128x128x128_uint8.raw");
  std::ofstream(path, std::ios::binary) << std::string(kBytes, char(value));
  return path;
}

// Loads `path`, running `fault` at the first progress call; the VolumeError's text, or "".
std::string loadWithFault(const std::string& path, const std::function<void()>& fault) {
  VolumeLoadOptions options;
  bool done = false;
  options.progress = [&](float) {
    if (!done) fault();
    done = true;
  };
  try {
    (void)loadVolume(path, options);
  } catch (const VolumeError& e) {
    EXPECT_TRUE(done) << "the load failed before the fault: " << e.what();
    return e.what();
  }
  return {};
}

TEST(VolumeFileFaults, AFileTruncatedWhileLoadingIsReportedAsChangedWithBothSizes) {
  test::ScratchDir dir;
  const std::string path = writeRaw(dir);
  const std::string error = loadWithFault(path, [&] { fs::resize_file(path, kBytes / 4 * 3); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("changed while it was being loaded"), std::string::npos) << error;
  EXPECT_NE(error.find(std::to_string(kBytes)), std::string::npos) << error;
  EXPECT_NE(error.find(std::to_string(kBytes / 4 * 3)), std::string::npos) << error;
}

TEST(VolumeFileFaults, AFileRewrittenInPlaceWhileLoadingIsReported) {
  test::ScratchDir dir;
  const std::string path = writeRaw(dir);
  const std::string error = loadWithFault(path, [&] {
    // Same size, other bytes, a later time (set explicitly: some file systems keep coarse times).
    const int fd = ::open(path.c_str(), O_WRONLY);
    ASSERT_GE(fd, 0);
    const std::string other(4096, '\x55');
    ASSERT_EQ(::pwrite(fd, other.data(), other.size(), 0), ssize_t(other.size()));
    const timespec times[2] = {{0, UTIME_NOW}, {0, UTIME_NOW}};
    struct stat st {};
    ::fstat(fd, &st);
    const timespec later[2] = {times[0], {st.st_mtim.tv_sec + 5, st.st_mtim.tv_nsec}};
    ASSERT_EQ(::futimens(fd, later), 0);
    ::close(fd);
  });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("modified while being read"), std::string::npos) << error;
}

TEST(VolumeFileFaults, AFileReplacedWhileLoadingIsReported) {
  test::ScratchDir dir;
  const std::string path = writeRaw(dir);
  const std::string error = loadWithFault(path, [&] {
    const std::string next = dir.file("next.raw");
    std::ofstream(next, std::ios::binary) << std::string(kBytes, '\x09');
    fs::rename(next, path);  // an editor's or a copy's atomic save
  });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("replaced or rewritten"), std::string::npos) << error;
}

TEST(VolumeFileFaults, AFileDeletedWhileLoadingIsReported) {
  test::ScratchDir dir;
  const std::string path = writeRaw(dir);
  const std::string error = loadWithFault(path, [&] { fs::remove(path); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("deleted while it was being loaded"), std::string::npos) << error;
}

TEST(VolumeFileFaults, AnUntouchedFileLoadsWithTheSameChecksInPlace) {
  test::ScratchDir dir;
  const std::string path = writeRaw(dir, 200);
  const std::string error = loadWithFault(path, [] {});
  EXPECT_EQ(error, "");
  const Volume v = loadVolume(path);
  EXPECT_EQ(v.dims(), glm::ivec3(kSide));
  EXPECT_EQ(v.as<std::uint8_t>()[kBytes - 1], 200);
}

TEST(VolumeFileFaults, AFifoGivenAsAVolumeIsRefusedWithoutBlocking) {
  test::ScratchDir dir;
  const std::string fifo = dir.file("pipe_4x4x4_uint8.raw");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    (void)loadVolume(fifo);
    FAIL() << "a FIFO was read as a volume";
  } catch (const VolumeError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vvrt
