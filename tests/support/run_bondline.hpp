#pragma once
// Runs the built bondline executable (BONDLINE_BINARY, defined for every test
// executable by tests/CMakeLists.txt) as a user would, and captures its output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace bondline::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout, and stderr unless told otherwise
};

inline CommandResult runBondline(const std::string& arguments, bool with_stderr = true) {
  const std::string command =
      std::string(BONDLINE_BINARY) + " " + arguments + (with_stderr ? " 2>&1" : " 2>/dev/null");
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace bondline::testing
