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

} // namespace bdem::app
