#pragma once
// The lowest eigenvalue of a large symmetric operator and its eigenvector, by its action and a
// preconditioner only: the locally optimal block preconditioned conjugate gradient method
// (LOBPCG, Knyazev 2001) with one vector. Each iteration applies the operator and the
// preconditioner once and takes the best vector of span{x, T r, p} (Rayleigh-Ritz on three
// vectors), so with a multigrid T it needs tens of iterations whatever the size: what tells a
// matrix-free DLSM block's unstable mode from a mechanism, and finds where it lives, when the
// assembled K would not fit a direct solver (statics/matrix_free_instability).
#include <functional>
#include <vector>

#include "linalg/LinearOperator.hpp"

namespace bdem {

struct LowestEigenpair {
  double value = 0;           ///< the Rayleigh quotient of `vector`
  std::vector<double> vector; ///< unit 2-norm
  double residual = 0;        ///< ||A v - value v||
  int iterations = 0;
  bool converged = false; ///< residual <= tolerance
  bool settled = false;   ///< the value fell by at most value_tolerance in 20 iterations
};

/// z = T r, T symmetric positive definite (an approximate inverse of A, or of A shifted).
using Preconditioner = std::function<std::vector<double>(const std::vector<double>&)>;

/// The lowest eigenpair of the symmetric operator A from `start` (any vector with a component
/// along the wanted eigenvector), until ||A v - value v|| <= tolerance, or the value (a Rayleigh
/// quotient: an upper bound of the lowest eigenvalue, falling at every step) falls by at most
/// value_tolerance in 20 iterations (0: never), or max_iterations.
/// The answer is the lowest only if the start is not orthogonal to its eigenvector (a start of
/// random entries is not) and the iteration does not stall at a higher one (it may, in theory,
/// as any Krylov method; in practice from a random start it finds the lowest).
LowestEigenpair lowest_eigenpair(const LinearOperator& A, const Preconditioner& T,
                                 std::vector<double> start, double tolerance,
                                 double value_tolerance, int max_iterations);

/// The same with a block of vectors (LOBPCG proper): the columns span the lowest starts.size()
/// eigenvectors together, Rayleigh-Ritz on [X, T R, P] made orthonormal by SVQB (Stathopoulos
/// and Wu 2002). Where the lowest eigenvalues cluster, one vector wanders inside the cluster and
/// converges at the rate of its tiny gaps; a block that holds the cluster converges at the rate
/// of the gap above it. Each iteration costs starts.size() actions and preconditionings. The
/// answer is the lowest pair, its tests as above; `block`, when given, receives the final
/// columns (a warm start for a nearby operator).
LowestEigenpair lowest_eigenpair_block(const LinearOperator& A, const Preconditioner& T,
                                       std::vector<std::vector<double>> starts, double tolerance,
                                       double value_tolerance, int max_iterations,
                                       std::vector<std::vector<double>>* block = nullptr);

} // namespace bdem
