#pragma once
// The static solve of a model whose K is too large to assemble (the DLSM's: hundreds of
// non-zeros per row), by an iterative backend on K's action (assembly/MatrixFreeStiffness),
// preconditioned on a pairwise stand-in with about 19 blocks a row (assembly/PairwiseBlockRows)
// and the rigid-body modes; checked as every static solve is, by the interactions' own action.
#include "assembly/DofMap.hpp"
#include "model/Model.hpp"
#include "solvers/LinearSolver.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {

struct MatrixFreeOptions {
  /// The stand-in's pairwise shear stiffness kt = shear_fraction * max(ks, 0) (a negative pair
  /// shear spring would not be positive definite). 0, the normal springs alone (rigid on the
  /// cubic lattice, whose diagonals brace it; and like the DLSM they leave rigid rotations free),
  /// is the best measured: at ks/kn = 0.2, 17 CG iterations on 40 x 42 x 8 against 34 with
  /// fraction 0.5 and 43 with 1 (a pair shear spring resists rotations, which the DLSM's does
  /// not), and as good at ks <= 0 (docs/dlsm.md).
  double shear_fraction = 0.0;
};

/// The stand-in's shear stiffness for the model's law under `o`.
double pairwise_shear_stiffness(const Model& model, const MatrixFreeOptions& o);

/// K u = f by `solver`'s factor_operator() (it must take an operator: PETSc), K applied from the
/// law (on a rank's part, its owned rows). A ModelError for a model it cannot take (not the
/// DLSM's energy reading, a part with too few layers of ghosts)
/// or cannot solve (a null space found by the backend's check; a Krylov breakdown, as a
/// non-definite K gives, which the assembled path locates).
StaticResult solve_static_matrix_free(const Model& model, const DofMap& dofs, LinearSolver& solver,
                                      const MatrixFreeOptions& options = {});

} // namespace bdem
