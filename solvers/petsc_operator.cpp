// factor_operator(): CG on an operator known by its action (a PETSc shell matrix), preconditioned
// on an assembled stand-in filled from block rows as factor_blocks() fills its matrix. The KSP is
// given (shell, stand-in), so PETSc's preconditioners (bdempmg, GAMG, Jacobi, ...) and their
// smoothers see the stand-in only (configure_solver turns PCMG's PCSetUseAmat off unless
// -bdem_pc_use_amat is given) and the shell is applied once per Krylov iteration, for the
// residuals and in the mechanism check. Under mpirun each rank applies its part's operator
// (owned rows, from its owned and ghost values).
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
  if (S.part) {
    // A rank's part: its owned rows' values and its ghosts' (the scatter solve() uses; the part
    // holds the layers of ghosts the operator's owned rows read); its owned rows of the result.
    PetscCall(VecScatterBegin(S.to_ghosts, x, S.x_ghost, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(S.to_ghosts, x, S.x_ghost, INSERT_VALUES, SCATTER_FORWARD));
    const PetscScalar* ga = nullptr;
    PetscCall(VecGetArrayRead(S.x_ghost, &ga));
    const PetscInt local = S.row1 - S.row0;
    for (long i = 0; i < n; ++i)
      S.op_x[i] = S.source[i] < local ? xa[S.source[i]] : ga[S.source[i] - local];
    PetscCall(VecRestoreArrayRead(S.x_ghost, &ga));
  } else {
    for (long i = 0; i < n; ++i)
      S.op_x[i] = xa[S.pad[i]];
  }
  S.op->apply(S.op_x.data(), S.op_y.data());
  for (long i = 0; i < n; ++i)
    if (S.owns(S.pad[i])) ya[S.pad[i] - S.row0] = S.op_y[i];
  for (PetscInt e : S.extra)
    ya[e - S.row0] = S.padding_diagonal * xa[e - S.row0];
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
  // On several ranks each applies its part's operator to its owned rows, the ghosts' values
  // scattered to it (shell_mult): a whole problem held by every rank is not split.
  if (size > 1 && !preconditioner.distribution.distributed)
    throw std::invalid_argument("PetscSolver::factor_operator on several ranks takes a rank's "
                                "part (BlockDistribution::parts), not a whole problem");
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

std::vector<double> PetscSolver::precondition(const std::vector<double>& r) {
  System& S = *sys_;
  if (!S.ksp || !S.op) throw std::logic_error("PetscSolver::precondition before factor_operator");
  if (S.part) throw std::logic_error("PetscSolver::precondition runs on one process");
  if (static_cast<long>(r.size()) != S.n)
    throw std::invalid_argument("PetscSolver::precondition: a vector of the wrong size");
  PC main = nullptr;
  petsc_check(KSPGetPC(S.ksp, &main), "KSPGetPC");
  PetscBool smooths_operator = PETSC_FALSE;
  petsc_check(PCGetUseAmat(main, &smooths_operator), "PCGetUseAmat");
  // The solve's own preconditioner is the stand-in's alone unless -bdem_pc_use_amat 1 made its
  // smoothers apply the operator: only then is a second one set up.
  if (smooths_operator && !S.stand_in_pc) {
    PCType type = nullptr;
    const char* prefix = nullptr;
    petsc_check(PCGetType(main, &type), "PCGetType");
    petsc_check(PCGetOptionsPrefix(main, &prefix), "PCGetOptionsPrefix");
    petsc_check(PCCreate(PETSC_COMM_WORLD, &S.stand_in_pc), "PCCreate");
    petsc_check(PCSetOptionsPrefix(S.stand_in_pc, prefix), "PCSetOptionsPrefix");
    petsc_check(PCSetType(S.stand_in_pc, type), "PCSetType");
    petsc_check(PCSetOperators(S.stand_in_pc, S.M, S.M), "PCSetOperators");
    petsc_check(PCSetUp(S.stand_in_pc), "PCSetUp");
  }
  PC pc = smooths_operator ? S.stand_in_pc : main;
  PetscScalar* a = nullptr;
  petsc_check(VecSet(S.b, 0.0), "VecSet"); // the padding rows: no load
  petsc_check(VecGetArray(S.b, &a), "VecGetArray");
  for (long i = 0; i < S.n; ++i)
    a[S.pad[i]] = r[i];
  petsc_check(VecRestoreArray(S.b, &a), "VecRestoreArray");
  petsc_check(PCApply(pc, S.b, S.r), "PCApply");
  std::vector<double> z(r.size());
  const PetscScalar* za = nullptr;
  petsc_check(VecGetArrayRead(S.r, &za), "VecGetArrayRead");
  for (long i = 0; i < S.n; ++i)
    z[i] = za[S.pad[i]];
  petsc_check(VecRestoreArrayRead(S.r, &za), "VecRestoreArrayRead");
  return z;
}

} // namespace bdem
