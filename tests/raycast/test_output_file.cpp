// ctest-labels: unit hostile
// Output files (output_file.h): only a regular file or nothing is replaced, a symbolic link is
// refused, a replaced file keeps its mode, errors carry the OS reason, and no temporary file
// survives an error or a SIGTERM/SIGINT in the middle of writing.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "vvrt/raycast/error.h"
#include "vvrt/raycast/output_file.h"
#include "vvrt/tests/support/test_volumes.h"

namespace vvrt {
namespace {

namespace fs = std::filesystem;

std::string contentsOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t temporaryFilesIn(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    n += e.path().filename().string().find(".tmp-") != std::string::npos;
  return n;
}

std::string errorOf(const std::string& path, const std::string& contents) {
  try {
    replaceFile(path, contents);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for " << path;
  return "";
}

TEST(OutputFile, OnlyRegularFilesAreReplaced) {
  test::ScratchDir dir;
  const std::string fifo = dir.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_NE(errorOf(fifo, "x").find("is a FIFO"), std::string::npos);
  EXPECT_TRUE(fs::is_fifo(fifo)) << "the FIFO must still be there";
  EXPECT_NE(errorOf(dir.path().string(), "x").find("is a directory"), std::string::npos);
  // /dev/null is a character device: as root, renaming over it would destroy it.
  EXPECT_NE(errorOf("/dev/null", "x").find("character device"), std::string::npos);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_EQ(temporaryFilesIn(dir.path()), 0u);
}

TEST(OutputFile, SymbolicLinksAreRefusedAndLeftAsTheyAre) {
  test::ScratchDir dir;
  const std::string target = dir.file("target.txt"), link = dir.file("link.txt");
  std::ofstream(target) << "precious";
  fs::create_symlink(target, link);
  const std::string m = errorOf(link, "overwritten");
  EXPECT_NE(m.find("symbolic link"), std::string::npos) << m;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(contentsOf(target), "precious");
}

TEST(OutputFile, AReplacedFileKeepsItsMode) {
  test::ScratchDir dir;
  const std::string path = dir.file("secret.json");
  std::ofstream(path) << "old";
  ASSERT_EQ(::chmod(path.c_str(), 0600), 0);
  replaceFile(path, "new");
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(contentsOf(path), "new");
  EXPECT_EQ(temporaryFilesIn(dir.path()), 0u);
}

TEST(OutputFile, ErrorsNameTheOsReason) {
  const std::string m = errorOf("/nonexistent-folder/x.png", "x");
  EXPECT_NE(m.find("/nonexistent-folder"), std::string::npos) << m;
  EXPECT_NE(m.find("No such file or directory"), std::string::npos) << m;
  EXPECT_EQ(m.find("Success"), std::string::npos) << m;
}

TEST(OutputFile, AFailingProducerLeavesTheOldFileAndNoTemporary) {
  test::ScratchDir dir;
  const std::string path = dir.file("out.txt");
  std::ofstream(path) << "old";
  EXPECT_THROW(replaceFileStreaming(path,
                                    [](const ByteSink& sink) {
                                      sink("half of it");
                                      throw InputError("the producer failed");
                                    }),
               InputError);
  EXPECT_EQ(contentsOf(path), "old");
  EXPECT_EQ(temporaryFilesIn(dir.path()), 0u);
}

TEST(OutputFile, ASignalWhileWritingRemovesTheTemporaryFile) {
  for (const int sig : {SIGTERM, SIGINT}) {
    test::ScratchDir dir;
    const std::string path = dir.file("out.txt");
    std::ofstream(path) << "old";
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      // The child is interrupted half-way through writing, as by Ctrl-C or kill.
      replaceFileStreaming(path, [sig](const ByteSink& sink) {
        sink("half of it");
        ::raise(sig);
      });
      ::_exit(0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "the signal must still end the process";
    EXPECT_EQ(temporaryFilesIn(dir.path()), 0u);
    EXPECT_EQ(contentsOf(path), "old");
  }
}

TEST(OutputFile, SameFileIsFoundThroughOtherNames) {
  test::ScratchDir dir;
  const std::string a = dir.file("a.png");
  EXPECT_TRUE(sameOutputFile(a, dir.file("./a.png")));
  EXPECT_TRUE(sameOutputFile(a, dir.file("sub/../a.png")));
  EXPECT_FALSE(sameOutputFile(a, dir.file("b.png")));
  std::ofstream(a) << "x";
  fs::create_hard_link(a, dir.file("hard.png"));
  EXPECT_TRUE(sameOutputFile(a, dir.file("hard.png")));
}

}  // namespace
}  // namespace vvrt
