#pragma once
// Supernodal Cholesky (CHOLMOD, SuiteSparse) with a fill-reducing ordering computed on the node
// graph (SymmetricMatrix::node_ptr: a particle's unknowns), a third the size of the matrix graph
// for three unknowns per node, and expanded to each node's unknowns; the dense supernode kernels
// run in the linked (Open)BLAS.
#include <memory>
#include <vector>

#include "solvers/LinearSolver.hpp"

namespace bdem {

/// The n x k matrix C of a low-rank change A +- C C^T, column-compressed in the factored matrix's
/// own numbering (rows in any order within a column; k may be 0).
struct LowRankColumns {
  std::vector<long> colptr{0}, rowind;
  std::vector<double> values;
  long columns() const { return static_cast<long>(colptr.size()) - 1; }
  /// Appends a column: rows and values of its non-zero entries.
  void add(const std::vector<long>& rows, const std::vector<double>& vals);
};

class CholmodSolver final : public LinearSolver {
public:
  explicit CholmodSolver(std::string ordering = "geometric");
  ~CholmodSolver() override;
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  std::string name() const override { return "cholmod"; }
  void analyse(const SymmetricMatrix& A) override;
  void factor(const SymmetricMatrix& A, double shift = 0.0) override;
  std::vector<double> solve(const std::vector<double>& b) override;

  bool suspect_singular() const override;
  /// CHOLMOD's cheap reciprocal condition estimate, (min diag L / max diag L)^2.
  double rcond() const;

  /// Changes the factor of A into one of A + C C^T (update) or A - C C^T (downdate) by CHOLMOD's
  /// rank-k modification (cholmod_l_updown), which turns the factor into a simplicial LDL' one;
  /// C's rows are permuted here by the factor's fill-reducing ordering, as updown requires.
  /// Returns false when the changed matrix is not (numerically) positive definite: a pivot of the
  /// LDL' factor at or below `pivot_tolerance` times its diagonal entry of the changed matrix (a
  /// mechanism); the factor is then of no use until factor() is called again.
  bool modify(bool update, const LowRankColumns& C, double pivot_tolerance = 1e-10);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string ordering_;
};

} // namespace bdem
