#pragma once
// What the matrix-free static solve says of a DLSM block whose K is not positive definite, when
// K is too large to assemble and factor (the paper's 200,000 particles): the assembled path's
// diagnosis (statics/instability) by the operator's action instead. The lowest eigenpair of K by
// LOBPCG preconditioned on the solve's own stand-in (linalg/lowest_eigenpair) tells an unstable
// mode (a negative eigenvalue) from a mechanism (zero), where it lives, and, since K is affine
// in ks (K(r) = K(0) + r kn K_s), the ks/kn below which this block loses definiteness: the root
// of lambda_min(r), a concave function of r (a minimum of affine ones), by Newton's method from
// the block's own ks, each step a few warm-started iterations.
#include <string>

#include "assembly/DofMap.hpp"
#include "model/Model.hpp"
#include "solvers/LinearSolver.hpp"

namespace bdem {

struct MatrixFreeInstability {
  double lowest = 0;        ///< K's lowest eigenvalue (negative: unstable)
  double scale = 0;         ///< the typical diagonal entry it is measured against
  bool converged = false;   ///< the eigenpair met its tolerance (else `lowest` is an upper bound)
  std::vector<double> mode; ///< its eigenvector, unit 2-norm, in the DofMap's unknowns
  double limit = NAN;       ///< the lowest ks/kn at which K is positive definite; NaN if unknown
  int iterations = 0;       ///< the eigensolver's, the Newton steps' included
};

/// `solver` holds the preconditioner of the solve that failed (factor_operator on m's stand-in),
/// which stays a good one for any ks <= 0 (the stand-in's shear spring is max(ks, 0)).
MatrixFreeInstability find_matrix_free_instability(const Model& m, const DofMap& dofs,
                                                   LinearSolver& solver);

/// The refusal's text: the mode's places (faces, edges, corners, interior), the particle it moves
/// most, and the limit, as statics/instability words the assembled diagnosis.
std::string describe_matrix_free_instability(const Model& m, const DofMap& dofs,
                                             const MatrixFreeInstability& found);

} // namespace bdem
