#include "solvers/PetscSolver.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "parallel/petsc_check.hpp"
#include "solvers/particle_multigrid.hpp"
#include "solvers/petsc_options.hpp"
#include "solvers/petsc_system.hpp"

namespace bdem {
namespace {
using Clock = std::chrono::steady_clock;
} // namespace

PetscSolver::PetscSolver() : sys_(std::make_unique<System>()) {
  petsc_ensure_initialized();
  register_particle_multigrid();
}
PetscSolver::~PetscSolver() = default;

void PetscSolver::note_multigrid() {
  PC pc = nullptr;
  petsc_check(KSPGetPC(sys_->ksp, &pc), "KSPGetPC");
  ParticleMultigridInfo info;
  const bool ours = particle_multigrid_info(pc, info);
  stats_.mg_aggregates = ours ? info.aggregates : 0;
  stats_.mg_coarse_rows = ours ? info.coarse_rows : 0;
  stats_.mg_dropped_columns = ours ? info.dropped_columns : 0;
}

std::vector<double> PetscSolver::solve(const std::vector<double>& rhs) {
  const auto t0 = Clock::now();
  System& S = *sys_;
  const UnprefixedOptions options;
  if (!S.ksp) throw std::logic_error("PetscSolver::solve before analyse/factor");
  if (static_cast<long>(rhs.size()) != S.n)
    throw std::invalid_argument("PetscSolver::solve: right-hand side of the wrong size");
  PetscScalar* a = nullptr;
  petsc_check(VecSet(S.b, 0.0), "VecSet");
  petsc_check(VecGetArray(S.b, &a), "VecGetArray");
  for (long i = 0; i < S.n; ++i)
    if (S.owns(S.pad[i])) a[S.pad[i] - S.row0] = rhs[i];
  petsc_check(VecRestoreArray(S.b, &a), "VecRestoreArray");
  PetscReal rtol = 0, atol = 0, dtol = 0;
  PetscInt max_it = 0;
  petsc_check(KSPGetTolerances(S.ksp, &rtol, &atol, &dtol, &max_it), "KSPGetTolerances");
  KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
  PetscInt its = 0, all_its = 0;
  PetscReal rn = 0, bn = 0;
  petsc_check(VecNorm(S.b, NORM_2, &bn), "VecNorm");
  // The answer is taken only if it meets the tolerance asked for (-ksp_rtol, -ksp_atol) by its
  // true residual, whatever the KSP tested (another norm, none for preonly) and whyever it
  // stopped. A KSP that met the tolerance by its own recurrence but not truly (round-off lets
  // the two drift apart by a few percent) goes on from its answer, at most twice.
  PetscBool guess = PETSC_FALSE; // the user's -ksp_initial_guess_nonzero, for the first pass
  petsc_check(KSPGetInitialGuessNonzero(S.ksp, &guess), "KSPGetInitialGuessNonzero");
  for (int pass = 0; pass < 3; ++pass) {
    petsc_check(KSPSetInitialGuessNonzero(S.ksp, pass > 0 ? PETSC_TRUE : guess),
                "KSPSetInitialGuessNonzero");
    petsc_check(KSPSolve(S.ksp, S.b, S.x), "KSPSolve");
    petsc_check(KSPGetConvergedReason(S.ksp, &reason), "KSPGetConvergedReason");
    petsc_check(KSPGetIterationNumber(S.ksp, &its), "KSPGetIterationNumber");
    all_its += its;
    petsc_check(MatMult(S.op_mat(), S.x, S.r), "MatMult");
    petsc_check(VecAYPX(S.r, -1.0, S.b), "VecAYPX");
    petsc_check(VecNorm(S.r, NORM_2, &rn), "VecNorm");
    const bool claimed = reason == KSP_CONVERGED_RTOL || reason == KSP_CONVERGED_ATOL;
    if (!claimed || rn <= std::max(rtol * bn, atol)) break;
  }
  petsc_check(KSPSetInitialGuessNonzero(S.ksp, guess), "KSPSetInitialGuessNonzero");
  its = all_its;
  stats_.iterations = static_cast<int>(its);
  stats_.residual = bn > 0 ? rn / bn : rn;
  stats_.solve_seconds = seconds_since(t0);
  if (!S.options_checked) { // every option that applies has been read by now
    S.options_checked = true;
    options.refuse_unused();
  }
  const bool met = rn <= std::max(rtol * bn, atol); // false for NaN
  if (reason < 0 || !met) {
    char reached[160];
    std::snprintf(reached, sizeof reached,
                  "after %d iterations: true residual ||b - K u||/||b|| = %.3e, asked for "
                  "rtol %.3g (atol %.3g)",
                  static_cast<int>(its), stats_.residual, static_cast<double>(rtol),
                  static_cast<double>(atol));
    const std::string msg = std::string("PETSc KSP ") +
                            (reason < 0 ? "did not converge: " : "stopped with ") +
                            KSPConvergedReasons[reason] + " " + reached;
    // Breakdowns mean an indefinite (singular) operator or preconditioner: a mechanism.
    if (reason == KSP_DIVERGED_BREAKDOWN || reason == KSP_DIVERGED_INDEFINITE_PC ||
        reason == KSP_DIVERGED_INDEFINITE_MAT || reason == KSP_DIVERGED_PC_FAILED ||
        reason == KSP_DIVERGED_BREAKDOWN_BICG)
      throw SingularSystem(msg, -1);
    throw SolveFailed(msg);
  }
  std::vector<double> out(S.n);
  if (S.part) { // the owned blocks' values and the ghosts'
    petsc_check(VecScatterBegin(S.to_ghosts, S.x, S.x_ghost, INSERT_VALUES, SCATTER_FORWARD),
                "VecScatter");
    petsc_check(VecScatterEnd(S.to_ghosts, S.x, S.x_ghost, INSERT_VALUES, SCATTER_FORWARD),
                "VecScatter");
    const PetscScalar *xa = nullptr, *ga = nullptr;
    petsc_check(VecGetArrayRead(S.x, &xa), "VecGetArrayRead");
    petsc_check(VecGetArrayRead(S.x_ghost, &ga), "VecGetArrayRead");
    const PetscInt local = S.row1 - S.row0;
    for (long i = 0; i < S.n; ++i)
      out[i] = S.source[i] < local ? xa[S.source[i]] : ga[S.source[i] - local];
    petsc_check(VecRestoreArrayRead(S.x_ghost, &ga), "VecRestoreArrayRead");
    petsc_check(VecRestoreArrayRead(S.x, &xa), "VecRestoreArrayRead");
    return out;
  }
  // The whole solution on every rank, so that everything after the solve stays as it is.
  Vec all = S.x;
  if (S.to_all) {
    petsc_check(VecScatterBegin(S.to_all, S.x, S.x_all, INSERT_VALUES, SCATTER_FORWARD),
                "VecScatter");
    petsc_check(VecScatterEnd(S.to_all, S.x, S.x_all, INSERT_VALUES, SCATTER_FORWARD),
                "VecScatter");
    all = S.x_all;
  }
  const PetscScalar* xa = nullptr;
  petsc_check(VecGetArrayRead(all, &xa), "VecGetArrayRead");
  for (long i = 0; i < S.n; ++i)
    out[i] = xa[S.pad[i]];
  petsc_check(VecRestoreArrayRead(all, &xa), "VecRestoreArrayRead");
  return out;
}

} // namespace bdem
