#pragma once
// Deterministic parallel sums and maxima for the explicit passes: each thread of a static
// schedule keeps its own partials, combined afterwards in thread order, so a given thread count
// always adds in the same order and gives bit-identical runs (no atomics, no reduction clause
// whose order the runtime picks).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace bdem {

struct ThreadPartials {
  std::vector<double> sum, sum2, sum3, max;
  explicit ThreadPartials(int threads)
      : sum(threads, 0.0), sum2(threads, 0.0), sum3(threads, 0.0), max(threads, 0.0) {}
  static double add(const std::vector<double>& v) {
    double s = 0;
    for (double x : v)
      s += x;
    return s;
  }
  double total() const { return add(sum); }
  double total2() const { return add(sum2); }
  double total3() const { return add(sum3); }
  double maximum() const { return *std::max_element(max.begin(), max.end()); }
};

/// Thread t's share [begin, end) of n iterations among `threads`, as OpenMP's schedule(static)
/// without a chunk size deals them (libgomp: one contiguous chunk each, the first n % threads
/// one longer): a loop that works in blocks of its own share adds its partials in the order a
/// plain `omp for schedule(static)` would.
struct StaticShare {
  std::size_t begin, end;
  StaticShare(std::size_t n, int t, int threads) {
    const auto T = static_cast<std::size_t>(threads), i = static_cast<std::size_t>(t);
    const std::size_t q = n / T, r = n % T;
    begin = i < r ? i * (q + 1) : i * q + r;
    end = begin + (i < r ? q + 1 : q);
  }
};

} // namespace bdem
