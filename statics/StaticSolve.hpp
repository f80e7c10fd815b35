#pragma once
// One linear static solve of a bonded model: assemble K and the wall load, factor, solve, check.
#include <stdexcept>
#include <string>
#include <vector>

#include "assembly/DofMap.hpp"
#include "model/Model.hpp"
#include "solvers/LinearSolver.hpp"

namespace bdem {

/// A model that cannot be solved as posed (mechanism, ...). The message says what and where.
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct StaticResult {
  std::vector<double> u; ///< full vector (Model::layout; eliminated/pinned DOFs are zero)
  std::vector<WallReaction> reactions;
  double residual = 0;       ///< ||K x - f|| / ||f|| of the assembled system
  double force_residual = 0; ///< max |net force| on a free DOF from the bond law / max |f|
  long unknowns = 0;
  double assemble_seconds = 0;
  bool analysis_reused = false; ///< the solver's symbolic analysis fitted K's pattern already
  std::size_t mechanism_particles = 0; ///< particles in the mechanisms given zero amplitude
  /// The backend that solved it when it is not the one the caller handed in (a non-symmetric
  /// law's solve: "umfpack"); empty otherwise.
  std::string solver;
  /// K was applied by its action, never assembled (statics/matrix_free_solve).
  bool matrix_free = false;
  double check_seconds = 0; ///< the force residual from the interactions' action, the reactions
  /// How a non-symmetric K's stability was established (statics/nonsymmetric_stability); empty
  /// for a symmetric one, whose factorisation is the test.
  std::string stability;
  SolverStats stats;
};

/// The unknowns of a model: each particle's components that its bond law makes stiff (the
/// others, which no spring touches, are eliminated).
DofMap model_unknowns(const Model& m);
/// Pins on `particle` the components whose uniform value the model's law does not resist (beyond
/// the rigid-body motions; the bonded disk's rotations when ks = 0 and dWR > 0), which removes
/// that mode.
void pin_floating(const Model& m, DofMap& dofs, int particle);

struct StaticOptions {
  /// A mechanism is an error (false), or is given zero amplitude (true): the answer is then the
  /// one orthogonal (in the diagonally scaled unknowns) to every mechanism, which the load does
  /// no work on; every bond stays in the model.
  bool zero_mechanisms = false;
};

StaticResult solve_static(const Model& model, const DofMap& dofs, LinearSolver& solver,
                          const StaticOptions& options = {});

} // namespace bdem
