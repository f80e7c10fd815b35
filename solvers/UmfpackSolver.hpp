#pragma once
// A direct solver for general (non-symmetric) sparse systems: SuiteSparse's UMFPACK (LU with
// partial pivoting, a column pre-ordering from COLAMD, iterative refinement). For the laws whose
// tangent is not symmetric (the DLSM's literal shear reading); the symmetric ones take CHOLMOD.
// Like the other backends it sees a matrix and vectors only, and an answer it gives has been
// checked: a singular or numerically singular matrix is a SingularSystem, a solve whose true
// residual is above the tolerance a SolveFailed.
#include <vector>

#include "linalg/SparseMatrix.hpp"
#include "solvers/LinearSolver.hpp"

namespace bdem {

class UmfpackSolver {
public:
  /// rcond_min: a factor whose reciprocal condition estimate (UMFPACK's: min over max of the
  /// absolute pivots of U) is below it is refused as numerically singular; tolerance: the
  /// largest ||b - A x|| / ||b|| a solve may leave.
  explicit UmfpackSolver(double rcond_min = 1e-14, double tolerance = 1e-9);
  ~UmfpackSolver();
  UmfpackSolver(const UmfpackSolver&) = delete;
  UmfpackSolver& operator=(const UmfpackSolver&) = delete;

  /// The pre-ordering and symbolic analysis of A's pattern; factor() of a matrix with the same
  /// pattern reuses it.
  void analyse(const SparseMatrix& A);
  /// The numeric LU of A (analysed first when its pattern is not the analysed one). A is copied:
  /// solve() refines against it.
  void factor(const SparseMatrix& A);
  /// x with A x = b, checked against A.
  std::vector<double> solve(const std::vector<double>& b) const;

  double rcond() const { return rcond_; }
  const SolverStats& stats() const { return stats_; }

private:
  void release();
  double rcond_min_, tolerance_, rcond_ = 0;
  double flops_estimate_ = 0; ///< the symbolic analysis's estimate of the factor's flops
  SparseMatrix A_;
  std::vector<long> analysed_colptr_, analysed_rowind_;
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  mutable SolverStats stats_;
};

} // namespace bdem
