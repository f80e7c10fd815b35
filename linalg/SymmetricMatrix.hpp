#pragma once
// A symmetric sparse matrix stored as its lower triangle in compressed sparse columns (the layout
// CHOLMOD takes without a copy), with its unknowns grouped into nodes (particles) so that solvers
// can order or block by node.
#include <cstdint>
#include <vector>

namespace bdem {

struct SymmetricMatrix {
  long n = 0;
  std::vector<long> colptr; ///< size n + 1
  std::vector<long> rowind; ///< sorted within each column, row >= column
  std::vector<double> values;
  std::vector<long> node_ptr;  ///< unknowns of node p are node_ptr[p] .. node_ptr[p+1]-1
  std::vector<double> node_xy; ///< node (particle) positions, x y per node; for orderings

  long nnz() const { return colptr.empty() ? 0 : colptr.back(); }
  long nodes() const { return static_cast<long>(node_ptr.size()) - 1; }
  /// y = A x using both triangles.
  std::vector<double> multiply(const std::vector<double>& x) const;
  std::vector<double> diagonal() const;
  /// A 64-bit fingerprint of n and the sparsity pattern (not the values): a solver keeps the
  /// symbolic analysis of a matrix with the same fingerprint.
  std::uint64_t pattern_hash() const;
};

} // namespace bdem
