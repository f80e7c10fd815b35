#pragma once
// One interface for every backend of the static solve: analyse a sparsity pattern once, factor (or
// set up) for given values, solve. A stiffness sweep calls factor() again without analyse().
// Backends see matrices, vectors, a near-null space and which components are unknowns; what the
// blocks are (particles, FEM nodes) is their callers' business.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "linalg/LinearOperator.hpp"
#include "linalg/SymmetricMatrix.hpp"
#include "solvers/BlockSystem.hpp"

namespace bdem {

/// The system has (numerically) no unique solution: a mechanism. `unknown` is where the backend
/// noticed it (-1 if it cannot say); diagnose_mechanism() finds which nodes are involved, unless
/// the backend found them itself on its own operator (`blocks`: the names of the blocks the
/// mechanism moves, as BlockDistribution gave them, ascending).
struct SingularSystem : std::runtime_error {
  long unknown;
  std::vector<long> blocks;
  SingularSystem(const std::string& what, long at, std::vector<long> moved = {})
      : std::runtime_error(what), unknown(at), blocks(std::move(moved)) {}
};

/// An iterative solve whose answer fails bdem's own check: the true residual ||b - A x|| / ||b||
/// (measured by bdem after the solve) is above the tolerance asked for. The message gives the
/// residual reached and the backend's reason.
struct SolveFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// An option for the backend that it cannot take or never used (a misspelt PETSc option).
struct SolverOptionError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// What a caller may say about the unknowns of the matrices it gives analyse(), for backends
/// whose preconditioner uses it (PETSc's multigrid aggregates whole blocks and interpolates the
/// near-null space; CHOLMOD needs none of it). Unknown i is component `component[i]` of its
/// node's block (SymmetricMatrix::node_ptr) of `block_size` components, so a node with fewer
/// unknowns lacks the others; `near_null_space` holds vectors in the unknowns.
struct UnknownLayout {
  int block_size = 0;
  std::vector<std::int8_t> component;
  std::vector<std::vector<double>> near_null_space;
};

struct SolverStats {
  double analyse_seconds = 0, factor_seconds = 0, solve_seconds = 0;
  double assemble_seconds = 0; ///< backends that fill their own matrix (factor_blocks)
  double probe_seconds = 0;    ///< PETSc: the mechanism check after the set-up
  double factor_nnz = 0;       ///< entries of the factor (direct solvers)
  double factor_flops = 0;     ///< floating-point operations of one numeric factorisation
  int iterations = 0;          ///< iterative solvers
  int probe_iterations = 0;    ///< PETSc: iterations of the mechanism check (PetscSolver.cpp)
  double residual = 0;         ///< iterative solvers: ||b - A x|| / ||b|| of the last solve
  int analyses = 0;            ///< symbolic analyses done so far (a value-only change reuses one)
  /// Multigrid built by bdem (PETSc's default preconditioner): aggregates of the finest level,
  /// rows of the coarse level below it, mode columns left out (dependent on their aggregate);
  /// 0 otherwise.
  long mg_aggregates = 0, mg_coarse_rows = 0, mg_dropped_columns = 0;
  std::string ordering;
};

struct SolverOptions {
  std::string type = "cholmod"; ///< or "petsc" (Krylov + preconditioner; ignores ordering)
  /// Fill-reducing ordering of the node graph (SymmetricMatrix::node_ptr), expanded to each
  /// node's unknowns: "geometric" (nested dissection by node coordinates), "nested_dissection"
  /// (METIS), "amd";
  /// or "cholmod" (CHOLMOD's own choice on the full matrix).
  std::string ordering = "geometric";
};

class LinearSolver {
public:
  virtual ~LinearSolver() = default;
  virtual std::string name() const = 0;
  virtual void analyse(const SymmetricMatrix& A) = 0;
  /// Numeric factorisation of A + shift * I (shift > 0 only for diagnosing mechanisms).
  virtual void factor(const SymmetricMatrix& A, double shift = 0.0) = 0;
  virtual std::vector<double> solve(const std::vector<double>& b) = 0;
  /// The layout of the unknowns of the matrices given to analyse() from now on (a hint: a
  /// backend that has no use for it ignores it).
  virtual void set_unknown_layout(UnknownLayout) {}
  /// Backends that build their own operator from block rows (PETSc: every MPI rank fills its own
  /// rows, and no SymmetricMatrix is formed) say so; solve_static then calls factor_blocks()
  /// instead of analyse() and factor(), and keeps the assembled path for diagnosing a mechanism.
  virtual bool builds_from_blocks() const { return false; }
  /// Fill the operator from the system's block rows and set up for it. Returns true when the
  /// structure of the previous call was kept (an equal structure_key: only values changed).
  /// Throws SingularSystem naming the blocks when the operator has a null space.
  virtual bool factor_blocks(BlockSystem) {
    throw std::logic_error(name() + " does not build its matrix from block rows");
  }
  /// Backends that solve with an operator known by its action only (PETSc: a Krylov method on
  /// it, preconditioned from an assembled stand-in) say so.
  virtual bool takes_operator() const { return false; }
  /// Set up for A (held on to: it must outlive the solves), the preconditioner built from the
  /// block rows of `preconditioner` (their unknowns must be A's, numbered as A's vectors). Throws
  /// SingularSystem naming the blocks when A has a null space.
  virtual void factor_operator(const LinearOperator&, BlockSystem) {
    throw std::logic_error(name() + " does not solve with an operator");
  }
  /// z = M^-1 r by the preconditioner of the last factor_operator() (an approximate inverse of
  /// the operator, symmetric positive definite): what an eigensolver on the operator uses to
  /// find its lowest mode (statics/matrix_free_instability). Backends without one throw.
  virtual std::vector<double> precondition(const std::vector<double>&) {
    throw std::logic_error(name() + " has no preconditioner to apply");
  }
  /// True when the last factorisation hints at a (numerically) singular matrix that did not
  /// stop it: a pivot at round-off level. The caller then looks for a mechanism.
  virtual bool suspect_singular() const { return false; }
  const SolverStats& stats() const { return stats_; }
  /// True when analyse() was last called on a matrix of A's size and sparsity pattern, so that
  /// factor(A) can reuse that analysis.
  bool analysed_for(const SymmetricMatrix& A) const {
    return analysed_ && pattern_ == A.pattern_hash();
  }

protected:
  /// Backends call this at the end of analyse().
  void remember_pattern(const SymmetricMatrix& A) {
    pattern_ = A.pattern_hash();
    analysed_ = true;
  }
  SolverStats stats_;

private:
  std::uint64_t pattern_ = 0;
  bool analysed_ = false;
};

std::unique_ptr<LinearSolver> make_solver(const SolverOptions& options);

} // namespace bdem
