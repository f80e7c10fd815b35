#include "app/command_support.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>

#include "app/commands.hpp"
#include "drivers/loading/LoadingTest.hpp"
#include "drivers/packings/PackingStyle.hpp"
#include "io/Summary.hpp"
#include "parallel/petsc_runtime.hpp"

namespace bdem::app {
namespace {
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s)
    q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}
} // namespace

void report_error(const std::string& text) {
  const std::string rank =
      mpi_world_size() > 1 ? "[rank " + std::to_string(mpi_world_rank()) + "] " : "";
  const std::string line = "bdem: " + rank + text + "\n";
  std::fflush(stdout);
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
}

int mpi_gate(const std::string& command) {
  if (mpi_world_size() == 1) return -1;
  if (command != "static" && command != "sweep" && command != "calibrate" && command != "compare") {
    if (is_output_rank())
      std::fprintf(stderr,
                   "bdem: %s runs on one process; under mpirun only static, sweep, calibrate and "
                   "compare run (with solver.type = \"petsc\")\n",
                   command.c_str());
    return 2;
  }
  if (!is_output_rank()) {
    // stderr stays: an error seen on one rank only must not vanish.
    FILE* quiet = std::freopen("/dev/null", "w", stdout);
    (void)quiet; // a failure leaves stdout closed, which is as quiet
    set_writes_files(false);
  }
  return -1;
}

void require_distributed_solver(const CaseConfig& c) {
  if (mpi_world_size() > 1 && c.solver.type != "petsc" && c.solver.type != "auto")
    throw CaseError(c.file + ": solver.type = \"" + c.solver.type + "\" runs on one process; " +
                    "under mpirun use --set solver.type=petsc");
}

void plot(const std::string& script, const std::string& target, const std::string& what) {
  if (!writes_files()) return;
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

std::string styles_help() {
  std::string t = "Loading tests (test.type) and the commands that run them:\n";
  for (const LoadingTest* test : loading_tests()) {
    t += "  ";
    t += test->name();
    t += ":";
    for (Command c : test->commands()) {
      t += t.back() == ':' ? " " : ", ";
      t += command_name(c);
    }
    t += "\n    ";
    t += test->description();
    t += "\n";
  }
  t += "bdem analyze and bdem strength take the packing and bonds of a case of any test.\n"
       "Packings (packing.type):";
  for (const PackingStyle* p : packing_styles()) {
    t += t.back() == ':' ? " " : ", ";
    t += p->name();
  }
  return t + "\n";
}

} // namespace bdem::app
