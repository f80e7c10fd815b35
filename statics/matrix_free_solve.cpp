#include "statics/matrix_free_solve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include "assembly/MatrixFreeStiffness.hpp"
#include "assembly/PairwiseBlockRows.hpp"
#include "parallel/petsc_runtime.hpp"
#include "statics/matrix_free_instability.hpp"
#include "statics/solve_checks.hpp"
#include "statics/solver_input.hpp"

namespace bdem {
namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Below -1e-9 kn an eigenvalue is negative, not a mechanism's zero carried by round-off (the
// eigenpair's residual tolerance is 1e-6 kn, its value's error about that squared over kn).
constexpr double kNegative = 1e-9;

// The diagnosis, or nothing found (converged false) when it cannot run (no preconditioner left
// by a set-up that failed).
MatrixFreeInstability unstable_mode(const Model& model, const DofMap& dofs, LinearSolver& solver) {
  try {
    return find_matrix_free_instability(model, dofs, solver);
  } catch (const std::exception&) {
    return {};
  }
}
} // namespace

double pairwise_shear_stiffness(const Model& model, const MatrixFreeOptions& o) {
  return o.shear_fraction * std::max(model.law.ks, 0.0);
}

StaticResult solve_static_matrix_free(const Model& model, const DofMap& dofs, LinearSolver& solver,
                                      const MatrixFreeOptions& options) {
  std::string why;
  if (!matrix_free_law(model, &why))
    throw ModelError("the matrix-free static solve cannot take this model: " + why);
  if (!solver.takes_operator())
    throw ModelError("the matrix-free static solve needs an iterative backend (PETSc); " +
                     solver.name() + " factors an assembled matrix");
  if (!(options.shear_fraction >= 0))
    throw ModelError("the matrix-free preconditioner's shear fraction must be >= 0");
  StaticResult r;
  r.unknowns = dofs.size();
  r.matrix_free = true;
  // A rank's part: its owned particles' unknowns come first, and add up to the whole model's.
  const long owned_unknowns = dofs.first(model.owned());
  if (model.part.active()) {
    double all = static_cast<double>(owned_unknowns);
    mpi_sum(&all, 1);
    r.unknowns = static_cast<long>(all);
  }
  const std::vector<double> f = static_load(model, dofs);
  auto t0 = Clock::now();
  const MatrixFreeStiffness K(model, dofs);
  BlockSystem stand_in = block_system(
      model, dofs,
      std::make_unique<PairwiseBlockRows>(model, dofs, pairwise_shear_stiffness(model, options)));
  r.assemble_seconds = since(t0); // the operator's clouds and the stand-in's structure
  std::vector<double> x;
  try {
    solver.factor_operator(K, std::move(stand_in));
    x = solver.solve(f);
  } catch (const SingularSystem& e) {
    // The backend's check finds a vector of no (or negative) energy: a mechanism, or on a DLSM
    // with negative ks an unstable mode, which the probe cannot tell apart from the former. K's
    // lowest eigenpair can (statics/matrix_free_instability), and says where the mode lives and
    // from which ks/kn on this block is stable. On one process: a rank's part would need the
    // eigensolver's dot products and the preconditioner over the ranks (not done).
    if (model.law.ks < 0 && !model.part.active()) {
      const MatrixFreeInstability found = unstable_mode(model, dofs, solver);
      if (found.lowest < -kNegative * found.scale)
        throw ModelError(describe_matrix_free_instability(model, dofs, found));
    }
    if (!e.blocks.empty())
      throw ModelError("the model has a mechanism or an unstable mode (K is singular or not "
                       "positive definite): " +
                       describe_mechanism(e.blocks) +
                       "; solver.type = \"cholmod\" locates an unstable mode");
    throw ModelError(std::string("the matrix-free solve broke down (") + e.what() +
                     "): the stiffness is singular or not positive definite (a negative "
                     "bonds.ks_ratio too far down?); solver.operator = \"assembled\" finds and "
                     "locates an unstable mode");
  }
  r.stats = solver.stats();
  r.assemble_seconds += r.stats.assemble_seconds;
  // ||K x - f|| / ||f|| by the operator itself (what the backend checked on its own rows).
  std::vector<double> Kx(x.size());
  K.apply(x.data(), Kx.data());
  double sums[2] = {0, 0}; // ||K x - f||^2, ||f||^2 over the owned rows (a ghost's is not whole)
  for (long i = 0; i < owned_unknowns; ++i)
    sums[0] += (Kx[i] - f[i]) * (Kx[i] - f[i]), sums[1] += f[i] * f[i];
  if (model.part.active()) mpi_sum(sums, 2);
  const double res = sums[0], fn = sums[1];
  r.residual = std::sqrt(res / fn);
  t0 = Clock::now();
  finish_static(model, dofs, f, x, r);
  r.check_seconds = since(t0);
  return r;
}

} // namespace bdem
