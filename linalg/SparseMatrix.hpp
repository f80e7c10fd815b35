#pragma once
// A general (not necessarily symmetric) square sparse matrix in compressed sparse columns, the
// layout UMFPACK takes without a copy. The symmetric laws assemble SymmetricMatrix (its lower
// triangle); a law whose tangent is not symmetric (the DLSM's literal shear spring, Eq. 28 read
// as acting on the bond's two particles only) needs both triangles, and a measure of how far from
// symmetric it is.
#include <vector>

#include "linalg/SymmetricMatrix.hpp"

namespace bdem {

struct SparseMatrix {
  long n = 0;
  std::vector<long> colptr; ///< size n + 1
  std::vector<long> rowind; ///< sorted within each column, each row once
  std::vector<double> values;

  /// Entries (row[k], col[k], value[k]); repeated positions are summed. std::invalid_argument
  /// for an index outside [0, n), a non-finite value or arrays of unequal lengths.
  static SparseMatrix from_triplets(long n, const std::vector<long>& row,
                                    const std::vector<long>& col, const std::vector<double>& value);
  /// Both triangles of a symmetric matrix.
  static SparseMatrix from_symmetric(const SymmetricMatrix& a);

  long nnz() const { return colptr.empty() ? 0 : colptr.back(); }
  std::vector<double> multiply(const std::vector<double>& x) const;
  /// ||A - A^T||_F / ||A||_F: 0 for a symmetric matrix (0 also for the zero matrix).
  double asymmetry() const;
};

} // namespace bdem
