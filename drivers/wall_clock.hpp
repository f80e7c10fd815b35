#pragma once
// The wall clock of the summaries' `seconds` fields.
#include <chrono>

namespace bdem {

using Clock = std::chrono::steady_clock;
/// Wall seconds since t.
inline double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

} // namespace bdem
