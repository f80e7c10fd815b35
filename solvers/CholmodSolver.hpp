#pragma once
// Supernodal Cholesky (CHOLMOD, SuiteSparse) with a fill-reducing ordering computed on the node
// graph (SymmetricMatrix::node_ptr: a particle's unknowns), a third the size of the matrix graph
// for three unknowns per node, and expanded to each node's unknowns; the dense supernode kernels
// run in the linked (Open)BLAS.
#include <memory>

#include "solvers/LinearSolver.hpp"

namespace bdem {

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

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string ordering_;
};

} // namespace bdem
