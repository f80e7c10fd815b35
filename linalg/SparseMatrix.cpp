#include "linalg/SparseMatrix.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace bdem {

SparseMatrix SparseMatrix::from_triplets(long n, const std::vector<long>& row,
                                         const std::vector<long>& col,
                                         const std::vector<double>& value) {
  if (n < 0) throw std::invalid_argument("SparseMatrix: negative size");
  if (row.size() != col.size() || row.size() != value.size())
    throw std::invalid_argument("SparseMatrix: row, column and value arrays of unequal lengths");
  for (std::size_t k = 0; k < row.size(); ++k) {
    if (row[k] < 0 || row[k] >= n || col[k] < 0 || col[k] >= n)
      throw std::invalid_argument("SparseMatrix: entry " + std::to_string(k) + " at (" +
                                  std::to_string(row[k]) + ", " + std::to_string(col[k]) +
                                  ") is outside a " + std::to_string(n) + " x " +
                                  std::to_string(n) + " matrix");
    if (!std::isfinite(value[k]))
      throw std::invalid_argument("SparseMatrix: entry " + std::to_string(k) + " at (" +
                                  std::to_string(row[k]) + ", " + std::to_string(col[k]) +
                                  ") is not finite");
  }
  // Sort the entries by (column, row), then sum each run of one position.
  std::vector<std::size_t> order(row.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return col[a] != col[b] ? col[a] < col[b] : row[a] < row[b];
  });
  SparseMatrix A;
  A.n = n;
  A.colptr.assign(static_cast<std::size_t>(n) + 1, 0);
  for (std::size_t q = 0; q < order.size(); ++q) {
    const std::size_t k = order[q];
    if (q > 0 && row[order[q - 1]] == row[k] && col[order[q - 1]] == col[k]) {
      A.values.back() += value[k];
      continue;
    }
    A.rowind.push_back(row[k]);
    A.values.push_back(value[k]);
    ++A.colptr[static_cast<std::size_t>(col[k]) + 1];
  }
  std::partial_sum(A.colptr.begin(), A.colptr.end(), A.colptr.begin());
  return A;
}

SparseMatrix SparseMatrix::from_symmetric(const SymmetricMatrix& a) {
  std::vector<long> row, col;
  std::vector<double> value;
  for (long c = 0; c < a.n; ++c)
    for (long k = a.colptr[c]; k < a.colptr[c + 1]; ++k) {
      row.push_back(a.rowind[k]), col.push_back(c), value.push_back(a.values[k]);
      if (a.rowind[k] != c)
        row.push_back(c), col.push_back(a.rowind[k]), value.push_back(a.values[k]);
    }
  return from_triplets(a.n, row, col, value);
}

std::vector<double> SparseMatrix::multiply(const std::vector<double>& x) const {
  if (static_cast<long>(x.size()) != n)
    throw std::invalid_argument("SparseMatrix::multiply: a vector of " + std::to_string(x.size()) +
                                " for " + std::to_string(n) + " columns");
  std::vector<double> y(static_cast<std::size_t>(n), 0.0);
  for (long c = 0; c < n; ++c)
    for (long k = colptr[c]; k < colptr[c + 1]; ++k)
      y[static_cast<std::size_t>(rowind[k])] += values[k] * x[static_cast<std::size_t>(c)];
  return y;
}

double SparseMatrix::asymmetry() const {
  // A - A^T from A's entries and those of its transpose, summed per position.
  std::vector<long> row, col;
  std::vector<double> value;
  double norm2 = 0;
  for (long c = 0; c < n; ++c)
    for (long k = colptr[c]; k < colptr[c + 1]; ++k) {
      row.push_back(rowind[k]), col.push_back(c), value.push_back(values[k]);
      row.push_back(c), col.push_back(rowind[k]), value.push_back(-values[k]);
      norm2 += values[k] * values[k];
    }
  if (norm2 == 0) return 0;
  const SparseMatrix d = from_triplets(n, row, col, value);
  double diff2 = 0;
  for (double v : d.values)
    diff2 += v * v;
  return std::sqrt(diff2 / norm2);
}

} // namespace bdem
