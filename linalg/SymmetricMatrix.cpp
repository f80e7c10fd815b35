#include "linalg/SymmetricMatrix.hpp"

namespace bdem {

std::vector<double> SymmetricMatrix::multiply(const std::vector<double>& x) const {
  std::vector<double> y(n, 0.0);
  for (long c = 0; c < n; ++c)
    for (long k = colptr[c]; k < colptr[c + 1]; ++k) {
      const long r = rowind[k];
      y[r] += values[k] * x[c];
      if (r != c) y[c] += values[k] * x[r];
    }
  return y;
}

std::vector<double> SymmetricMatrix::diagonal() const {
  std::vector<double> d(n, 0.0);
  for (long c = 0; c < n; ++c)
    if (colptr[c] < colptr[c + 1] && rowind[colptr[c]] == c) d[c] = values[colptr[c]];
  return d;
}

std::uint64_t SymmetricMatrix::pattern_hash() const {
  // FNV-1a over the index arrays, one 64-bit word at a time.
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t v) { h = (h ^ v) * 1099511628211ull; };
  mix(static_cast<std::uint64_t>(n));
  for (long v : colptr)
    mix(static_cast<std::uint64_t>(v));
  for (long v : rowind)
    mix(static_cast<std::uint64_t>(v));
  return h;
}

} // namespace bdem
