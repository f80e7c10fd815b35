#pragma once
// Command-line helpers shared by the benchmark harnesses.
#include <sstream>
#include <string>
#include <vector>

namespace bdem::bench {

/// "1e4,1e5,1e6" -> {1e4, 1e5, 1e6}.
inline std::vector<double> number_list(const char* s) {
  std::vector<double> v;
  std::stringstream in(s);
  for (std::string t; std::getline(in, t, ',');)
    v.push_back(std::stod(t));
  return v;
}

} // namespace bdem::bench
