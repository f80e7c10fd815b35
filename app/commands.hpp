#pragma once
#include <string>
#include <vector>

namespace bdem::app {

struct StaticArgs {
  std::string case_file;
  std::vector<std::string> overrides;
  std::string out_dir;       ///< empty: out/<case name>
  std::string petsc_options; ///< `static --petsc "..."`: PETSc options for solver.type = "petsc"
};

/// Returns the process exit status; prints results on stdout and errors on stderr.
int run_static(const StaticArgs& a);

struct ExplicitArgs : StaticArgs {
  long every = 0;          ///< frames every K steps (0: first and last)
  long history_every = 10; ///< history rows every K steps
  bool quiet = false;
  long checkpoint_every = 0;       ///< DIR/checkpoint.h5 every K steps (0: none)
  std::vector<double> frame_times; ///< frames also at the first step reaching each (s)
};

int run_explicit(const ExplicitArgs& a);
/// `bdem resume DIR`: an explicit run from DIR/checkpoint.h5 on, into DIR (a.out_dir).
int run_resume(const ExplicitArgs& a);
int run_crosscheck(const ExplicitArgs& a);
struct StrengthArgs : ExplicitArgs {
  bool plot = true;        ///< strength.png by scripts/plot_strength when matplotlib is there
  std::string plot_script; ///< the script's path
};
/// `bdem strength CASE`: the case as a UCS to failure and as a Brazilian test, and the ratio.
int run_strength(const StrengthArgs& a);
int run_analyze(const StaticArgs& a);

struct CompareArgs : StaticArgs {
  bool plot = true;
  std::string plot_script; ///< scripts/plot_compare
};
int run_compare(const CompareArgs& a);

struct SweepArgs : StaticArgs {
  std::vector<std::string> vary; ///< KEY=V1,V2,... or KEY=START:STOP:STEP
  bool quiet = false;
  bool plot = true;        ///< make PNGs with scripts/plot_sweep when Python has matplotlib
  std::string plot_script; ///< the script's path (found next to the binary's source tree)
};

int run_sweep(const SweepArgs& a);

struct CalibrateArgs : StaticArgs {
  double E = 0, nu = 0;
  std::string plane = "stress"; ///< or "strain": the targets are E', nu'
  std::string modulus = "eq30";
  std::string poisson = "eq29";
};

int run_calibrate(const CalibrateArgs& a);

/// scripts/<name> of the source tree the binary was built from: found from the binary's place
/// (build/<preset>/bdem), else from the source folder it was configured in.
std::string plot_script_path(const char* argv0, const std::string& name = "plot_sweep");

} // namespace bdem::app
