#pragma once
#include <string>
#include <vector>

namespace bdem::app {

struct StaticArgs {
  std::string case_file;
  std::vector<std::string> overrides;
  std::string out_dir; ///< empty: out/<case name>
};

/// Returns the process exit status; prints results on stdout and errors on stderr.
int run_static(const StaticArgs& a);

struct ExplicitArgs : StaticArgs {
  long every = 0;          ///< frames every K steps (0: first and last)
  long history_every = 10; ///< history rows every K steps
  bool quiet = false;
};

int run_explicit(const ExplicitArgs& a);
int run_crosscheck(const ExplicitArgs& a);
int run_analyze(const StaticArgs& a);

} // namespace bdem::app
