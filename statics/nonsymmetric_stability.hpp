#pragma once
// Whether the static equilibrium of a non-symmetric stiffness (the DLSM's pair reading of Eq. 28,
// docs/dlsm.md) is stable, before its answer is given: M u'' = -K u grows without load when K has
// an eigenvalue with a negative real part. Two tests, cheapest first:
//   1. the symmetric part (K + K^T) / 2 positive definite (CHOLMOD factors it): then
//      Re(x* K x) > 0 for every x, so every eigenvalue has a positive real part: stable, proved;
//   2. otherwise the eigenvalues of K nearest zero, by Arnoldi on K^-1 (the LU at hand): an
//      instability of a law whose ks is lowered enters through zero (the crossing eigenvalue is
//      real, docs/dlsm.md), so it is among the nearest; a negative real part is an instability,
//      none among them is stability as far as that test sees (said so in the summary).
#include <string>
#include <vector>

#include "assembly/DofMap.hpp"
#include "linalg/SparseMatrix.hpp"
#include "model/Model.hpp"
#include "solvers/UmfpackSolver.hpp"

namespace bdem {

struct NonsymmetricStability {
  bool symmetric_part_definite = false;
  int eigenvalues_checked = 0; ///< converged eigenvalues of K nearest zero (test 2 only)
  double lowest_real = 0;      ///< the smallest real part among them
  double lowest_imag = 0;      ///< and that eigenvalue's imaginary part
  std::vector<double> mode;    ///< its eigenvector's real part, over the unknowns
  bool unstable() const { return !symmetric_part_definite && lowest_real < 0; }
  /// One line for the summary: which test showed what.
  std::string describe() const;
};

/// K's stability; `lu` holds K's factor. `eigenvalues`: how many nearest zero test 2 looks for.
NonsymmetricStability nonsymmetric_stability(const SparseMatrix& K, const DofMap& dofs,
                                             const UmfpackSolver& lu, int eigenvalues = 24);

/// The static solve's error message for an unstable non-symmetric K: where its mode lives and,
/// for a negative ks, the ks/kn above which this model is stable (bisection to 1e-3, for the
/// models of up to 30,000 unknowns).
std::string describe_nonsymmetric_instability(const Model& m, const DofMap& dofs,
                                              const NonsymmetricStability& s);

} // namespace bdem
