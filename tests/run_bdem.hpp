#pragma once
// The real `bdem` binary (BDEM_EXE, set by tests/CMakeLists.txt) run as a user runs it: its exit
// status and everything it printed, stdout and stderr together.
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace bdem_test {

struct CliRun {
  int status; ///< the exit status; -1 when it did not exit normally (a signal)
  std::string output;
};

inline CliRun run_bdem(const std::string& args) {
  const std::string cmd = std::string(BDEM_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p))
    out += buf;
  const int st = p ? pclose(p) : -1;
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

} // namespace bdem_test
