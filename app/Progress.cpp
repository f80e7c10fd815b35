#include "app/Progress.hpp"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace bdem::app {

Progress::Progress(bool quiet)
    : quiet_(quiet), tty_(::isatty(2) == 1), start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::update(long step, double fraction, double eta, const std::string& text) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (since_last < (tty_ ? 0.2 : 10.0)) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = (step - last_step_) / since_last;
  last_ = now;
  last_step_ = step;
  if (tty_) {
    const int width = 24;
    const int filled = static_cast<int>(width * std::min(1.0, std::max(0.0, fraction)));
    std::string bar(filled, '#');
    bar.resize(width, '.');
    char left[32] = "ETA ?";
    if (eta >= 0) std::snprintf(left, sizeof left, "ETA %.0fs", eta);
    std::fprintf(stderr, "\r[%s] step %ld  %s  %.0f steps/s  %s   ", bar.c_str(), step,
                 text.c_str(), rate, left);
    drawn_ = true;
  } else {
    std::fprintf(stderr, "step %ld (%.0f s): %s, %.0f steps/s\n", step, elapsed, text.c_str(),
                 rate);
  }
  std::fflush(stderr);
}

void Progress::done() {
  if (drawn_ && !quiet_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

} // namespace bdem::app
