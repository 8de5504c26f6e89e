// ctest-labels: unit exhibit
// The exhibit's log file (app/commands/exhibit_log.h): capped in size by rotation, the newest
// lines in FILE, older ones in FILE.1 .. FILE.keep, nothing beyond; a path that cannot be written
// leaves the exhibit running.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "vvrt/app/commands/exhibit_log.h"
#include "vvrt/tests/support/test_output.h"

namespace vvrt::cli {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ExhibitLog, RotatesAtItsCapAndKeepsThreeOldFiles) {
  const fs::path dir = test::outputDir("app_exhibit_log");
  for (const char* f : {"x.log", "x.log.1", "x.log.2", "x.log.3", "x.log.4"}) fs::remove(dir / f);
  const std::string line(99, 'a');  // 100 bytes with its newline
  {
    RotatingLog log((dir / "x.log").string(), 1024, 3);
    for (int i = 0; i < 100; ++i) log.write(line.substr(0, 90) + std::to_string(1000 + i));
  }
  EXPECT_LE(fs::file_size(dir / "x.log"), 1024u);
  EXPECT_TRUE(fs::exists(dir / "x.log.1"));
  EXPECT_TRUE(fs::exists(dir / "x.log.3"));
  EXPECT_FALSE(fs::exists(dir / "x.log.4"));
  EXPECT_NE(slurp(dir / "x.log").find("1099"), std::string::npos);    // the newest line
  EXPECT_EQ(slurp(dir / "x.log.3").find("1000"), std::string::npos);  // the oldest are gone
  // A new run appends to the file it finds.
  {
    RotatingLog log((dir / "x.log").string(), 1024, 3);
    log.write("again");
  }
  EXPECT_NE(slurp(dir / "x.log").find("again"), std::string::npos);
}

TEST(ExhibitLog, AnUnwritablePathIsSaidAndTheLogGoesOnWithoutAFile) {
  testing::internal::CaptureStderr();
  RotatingLog log("/proc/vvrt-no-such/exhibit.log", 4096, 3);
  log.write("nowhere");  // no crash, no throw
  log.write("still nowhere");
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("cannot write the log /proc/vvrt-no-such/exhibit.log"), std::string::npos) << err;
  EXPECT_EQ(err.find("cannot write", err.find("cannot write") + 1), std::string::npos) << "said once: " << err;
}

}  // namespace
}  // namespace vvrt::cli
