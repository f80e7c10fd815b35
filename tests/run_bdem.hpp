#pragma once
// The real `bdem` binary (BDEM_EXE, set by tests/CMakeLists.txt) run as a user runs it: its exit
// status and everything it printed, stdout and stderr together.
#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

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

/// A fresh, empty folder for one test's files: TMPDIR/bdem_<prefix>_<name>_<pid>.
inline std::filesystem::path scratch_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() /
      ("bdem_" + prefix + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

} // namespace bdem_test
