#pragma once
// Progress of a long run on stderr: a bar redrawn in place on a terminal, one line every ten
// seconds or so in a pipe or CI log, nothing with --quiet.
#include <chrono>
#include <string>

namespace bdem::app {

class Progress {
public:
  explicit Progress(bool quiet);
  /// fraction: how far the run is (0..1); eta: seconds left (< 0: unknown); text: after the bar.
  void update(long step, double fraction, double eta, const std::string& text);
  void done();

private:
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
  long last_step_ = 0;
  bool drawn_ = false;
};

} // namespace bdem::app
