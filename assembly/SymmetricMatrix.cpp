#include "assembly/SymmetricMatrix.hpp"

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

} // namespace bdem
