// The Khronos glTF-Validator run on a file (tools/gltf-validator/validate.js, installed by
// scripts/setup.sh with npm). Header-only. A test skips, saying so, only where node itself is
// missing; a missing validator package fails the test with node's message, since the set-up
// installs it wherever node is.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace vvrt::test {

struct GltfValidation {
  bool ran = false;    // false: node is not installed (why says so)
  int exitCode = -1;   // 0: no errors (warnings and infos are in the report)
  std::string report;  // the validator's lines, or why it did not run
};

// Every file in one run of the validator (one node start): exitCode 0 when none has an error.
inline GltfValidation validateGltf(const std::vector<std::string>& files) {
  GltfValidation v;
  if (std::system("command -v node >/dev/null 2>&1") != 0) {
    v.report = "node is not installed, so the Khronos glTF-Validator cannot run (scripts/setup.sh installs nodejs)";
    return v;
  }
  std::string command = "node '" VVRT_SOURCE_DIR "/tools/gltf-validator/validate.js'";
  for (const std::string& file : files) command += " '" + file + "'";
  command += " 2>&1";
  FILE* p = popen(command.c_str(), "r");
  if (!p) {
    v.report = "cannot run " + command;
    return v;
  }
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) v.report.append(buf.data(), n);
  const int status = pclose(p);
  v.ran = true;
  v.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return v;
}

inline GltfValidation validateGltf(const std::string& file) { return validateGltf(std::vector<std::string>{file}); }

}  // namespace vvrt::test
