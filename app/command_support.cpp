#include "app/command_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>

#include "app/commands.hpp"

namespace bdem::app {
namespace {
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s)
    q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}
} // namespace

void plot(const std::string& script, const std::string& target, const std::string& what) {
  const std::string cmd = shell_quote(script) + " " + shell_quote(target) + " 2>/dev/null";
  std::fflush(stdout);
  const int status = std::system(cmd.c_str());
  if (status != 0) {
    const bool no_matplotlib = WIFEXITED(status) && WEXITSTATUS(status) == 3;
    std::printf("  plots skipped: %s; %s is complete (plot later with %s %s)\n",
                no_matplotlib ? "python3-matplotlib is not installed" : "plotting failed",
                what.c_str(), script.c_str(), target.c_str());
  }
}

std::string plot_script_path(const char* argv0, const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) exe = fs::absolute(argv0, ec);
  const fs::path near = exe.parent_path().parent_path().parent_path() / "scripts" / name;
  if (fs::exists(near, ec)) return near.string();
  return std::string(BDEM_SOURCE_DIR) + "/scripts/" + name;
}

} // namespace bdem::app
