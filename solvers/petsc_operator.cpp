// factor_operator(): CG on an operator known by its action (a PETSc shell matrix), preconditioned
// on an assembled stand-in filled from block rows as factor_blocks() fills its matrix. The KSP is
// given (shell, stand-in), so PETSc's preconditioners (bdempmg, GAMG, Jacobi, ...) and their
// smoothers see the stand-in only (configure_solver turns PCMG's PCSetUseAmat off unless
// -bdem_pc_use_amat is given) and the shell is applied once per Krylov iteration, for the
// residuals and in the mechanism check.
#include <chrono>
#include <stdexcept>

#include "parallel/petsc_check.hpp"
#include "solvers/petsc_options.hpp"
#include "solvers/petsc_system.hpp"

namespace bdem {
namespace {

using Clock = std::chrono::steady_clock;

// y = A x in PETSc's rows: the caller's unknowns through S.pad, the padding rows (components
// that are no unknowns) the stand-in's decoupled diagonal, as in M.
PetscErrorCode shell_mult(Mat shell, Vec x, Vec y) {
  PetscFunctionBeginUser;
  void* ctx = nullptr;
  PetscCall(MatShellGetContext(shell, &ctx));
  auto& S = *static_cast<PetscSolver::System*>(ctx);
  const PetscScalar* xa = nullptr;
  PetscScalar* ya = nullptr;
  PetscCall(VecGetArrayRead(x, &xa));
  PetscCall(VecGetArray(y, &ya));
  const long n = S.n;
  for (long i = 0; i < n; ++i)
    S.op_x[i] = xa[S.pad[i]];
  S.op->apply(S.op_x.data(), S.op_y.data());
  for (long i = 0; i < n; ++i)
    ya[S.pad[i]] = S.op_y[i];
  for (PetscInt e : S.extra)
    ya[e] = S.padding_diagonal * xa[e];
  PetscCall(VecRestoreArray(y, &ya));
  PetscCall(VecRestoreArrayRead(x, &xa));
  PetscFunctionReturn(0);
}

} // namespace

void PetscSolver::factor_operator(const LinearOperator& A, BlockSystem preconditioner) {
  if (!preconditioner.rows)
    throw std::invalid_argument("PetscSolver::factor_operator: no preconditioner rows");
  PetscMPIInt size = 1;
  petsc_check(MPI_Comm_size(PETSC_COMM_WORLD, &size), "MPI_Comm_size");
  if (size > 1 || preconditioner.distribution.distributed)
    throw std::invalid_argument("PetscSolver::factor_operator runs on one process");
  const UnprefixedOptions options;
  auto t0 = Clock::now();
  System& S = *sys_;
  S.want_csr = true; // the stand-in's values in place (petsc_block_matrix.cpp)
  build_structure(preconditioner);
  if (A.size() != S.n)
    throw std::invalid_argument("PetscSolver::factor_operator: the operator's size is not the "
                                "preconditioner rows' unknowns");
  preconditioner.distribution = {};
  preconditioner.near_null_space.clear();
  stats_.analyse_seconds = seconds_since(t0);

  t0 = Clock::now();
  fill_values(*preconditioner.rows);
  preconditioner.rows.reset();
  S.op = &A;
  S.op_x.assign(S.n, 0.0), S.op_y.assign(S.n, 0.0);
  PetscInt N = 0;
  petsc_check(MatGetSize(S.M, &N, nullptr), "MatGetSize");
  petsc_check(MatCreateShell(PETSC_COMM_WORLD, S.row1 - S.row0, S.row1 - S.row0, N, N, &S, &S.A),
              "MatCreateShell");
  petsc_check(MatShellSetOperation(S.A, MATOP_MULT, reinterpret_cast<void (*)(void)>(shell_mult)),
              "MatShellSetOperation");
  petsc_check(MatSetBlockSize(S.A, S.bs), "MatSetBlockSize");
  petsc_check(MatSetOption(S.A, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption");
  stats_.assemble_seconds = seconds_since(t0);
  t0 = Clock::now();
  // The stand-in is multiplied by the smoothers every cycle: on all threads, as the operator.
  S.threaded_mult = solver_switch("threaded_mult", true);
  S.set_up(0.0);
  stats_.factor_seconds = seconds_since(t0);
  note_multigrid();
  t0 = Clock::now();
  check_for_mechanism();
  stats_.probe_seconds = seconds_since(t0);
}

} // namespace bdem
