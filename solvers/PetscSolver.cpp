#include "solvers/PetscSolver.hpp"

#include <petscksp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace bdem {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int saved_argc = 0;
char** saved_argv = nullptr;

// PETSc's default handler prints a traceback on stderr and leaves only a code; ours keeps the
// first message of the chain so that the exception can say what went wrong.
std::string last_petsc_error;
PetscErrorCode keep_message(MPI_Comm, int, const char* func, const char*, PetscErrorCode n,
                            PetscErrorType p, const char* mess, void*) {
  if (p == PETSC_ERROR_INITIAL)
    last_petsc_error = std::string(mess ? mess : "") + " (in " + (func ? func : "?") + ")";
  return n;
}

void check(PetscErrorCode e, const char* what) {
  if (e == 0) return;
  std::string text = last_petsc_error;
  if (text.empty()) {
    const char* generic = nullptr;
    PetscErrorMessage(e, &generic, nullptr);
    text = generic ? generic : "unknown error";
  }
  last_petsc_error.clear();
  throw std::runtime_error(std::string("PETSc ") + what + ": " + text);
}

// One PETSc (and MPI) start per process, finished at exit. A program that initialised PETSc
// itself keeps ownership of the finalisation.
class Runtime {
public:
  Runtime() {
    PetscBool already = PETSC_FALSE;
    PetscInitialized(&already);
    if (already) return;
    // The process keeps its own signal handling (sanitizers, core dumps); PETSc's handler would
    // turn a crash into a PETSc error message.
    PetscOptionsSetValue(nullptr, "-no_signal_handler", nullptr);
    PetscErrorCode e = saved_argv ? PetscInitialize(&saved_argc, &saved_argv, nullptr, nullptr)
                                  : PetscInitializeNoArguments();
    if (e) throw std::runtime_error("PetscInitialize failed with error " + std::to_string(e));
    owned_ = true;
    PetscPushErrorHandler(keep_message, nullptr);
  }
  ~Runtime() {
    PetscBool done = PETSC_FALSE;
    PetscFinalized(&done);
    if (owned_ && !done) PetscFinalize();
  }
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

private:
  bool owned_ = false;
};

bool petsc_alive() {
  PetscBool init = PETSC_FALSE, done = PETSC_FALSE;
  PetscInitialized(&init);
  PetscFinalized(&done);
  return init && !done;
}

int block_size(const SymmetricMatrix& A) {
  long bs = 1;
  for (long p = 0; p < A.nodes(); ++p)
    bs = std::max(bs, A.node_ptr[p + 1] - A.node_ptr[p]);
  return static_cast<int>(bs);
}

// Slot (component within the node's block) of the k-th of a node's `count` unknowns. A full node
// is (ux, uy[, theta]); a node short of unknowns had ux pinned first (and theta after it), as
// UcsTest and PunchTest do.
int slot(int count, int bs, int k) {
  if (count == bs || bs == 1) return k;
  return k + 1 <= bs - 1 ? k + 1 : k;
}

} // namespace

void petsc_remember_args(int argc, char** argv) {
  saved_argc = argc;
  saved_argv = argv;
}

void petsc_ensure_initialized() {
  static Runtime runtime;
}

void petsc_insert_options(const std::string& options) {
  petsc_ensure_initialized();
  check(PetscOptionsInsertString(nullptr, options.c_str()), "options");
}

void petsc_clear_option(const std::string& name) {
  petsc_ensure_initialized();
  check(PetscOptionsClearValue(nullptr, name.c_str()), "options");
}

bool is_output_rank() {
  int init = 0, done = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&done);
  if (!init || done) return true;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank == 0;
}

int mpi_world_size() {
  int init = 0, done = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&done);
  if (init && !done) {
    int size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size;
  }
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
    if (const char* v = std::getenv(var)) {
      const int size = std::atoi(v);
      if (size > 0) return size;
    }
  return 1;
}

std::vector<std::vector<double>> rigid_body_modes(const SymmetricMatrix& A) {
  const int bs = block_size(A);
  const long nodes = A.nodes();
  double xc = 0, yc = 0;
  for (long p = 0; p < nodes; ++p)
    xc += A.node_xy[2 * p], yc += A.node_xy[2 * p + 1];
  if (nodes > 0) xc /= nodes, yc /= nodes;
  std::vector<std::vector<double>> modes(3, std::vector<double>(A.n, 0.0));
  for (long p = 0; p < nodes; ++p) {
    const int count = static_cast<int>(A.node_ptr[p + 1] - A.node_ptr[p]);
    // Centred coordinates keep the rotation mode of the same size as the translations.
    const double x = A.node_xy[2 * p] - xc, y = A.node_xy[2 * p + 1] - yc;
    for (int k = 0; k < count; ++k) {
      const long i = A.node_ptr[p] + k;
      switch (slot(count, bs, k)) {
      case 0:
        modes[0][i] = 1, modes[2][i] = -y;
        break;
      case 1:
        modes[1][i] = 1, modes[2][i] = x;
        break;
      default:
        modes[2][i] = 1;
        break;
      }
    }
  }
  return modes;
}

// PETSc sees a matrix of bs unknowns on every node: the unknowns a node lacks (pinned DOFs) are
// padded with decoupled identity rows, so that the block size, which GAMG uses to aggregate
// whole particles, stays that of the particles. The padding carries a zero load and comes out
// zero; it never changes the answer.
struct PetscSolver::Impl {
  Mat M = nullptr;
  KSP ksp = nullptr;
  Vec x = nullptr, b = nullptr, r = nullptr;
  Vec x_all = nullptr;         ///< the whole solution, on every rank
  VecScatter to_all = nullptr; ///< x -> x_all
  PetscInt row0 = 0, row1 = 0; ///< PETSc rows this rank owns: whole particle blocks
  int bs = 1;
  long n = 0;                  ///< real unknowns
  std::vector<PetscInt> pad;   ///< real unknown -> PETSc row
  std::vector<PetscInt> extra; ///< PETSc rows that are padding
  double padding_diagonal = 1;

  void release() {
    if (!petsc_alive()) return; // PETSc finished first (at exit): its memory went with it
    if (ksp) KSPDestroy(&ksp);
    if (M) MatDestroy(&M);
    if (x) VecDestroy(&x);
    if (b) VecDestroy(&b);
    if (r) VecDestroy(&r);
    if (to_all) VecScatterDestroy(&to_all);
    if (x_all) VecDestroy(&x_all);
  }
  bool owns(PetscInt row) const { return row >= row0 && row < row1; }
  ~Impl() { release(); }
};

PetscSolver::PetscSolver() : impl_(std::make_unique<Impl>()) {
  petsc_ensure_initialized();
}
PetscSolver::~PetscSolver() = default;

void PetscSolver::analyse(const SymmetricMatrix& A) {
  const auto t0 = Clock::now();
  auto& I = *impl_;
  I.release();
  I.ksp = nullptr, I.M = nullptr, I.x = I.b = I.r = I.x_all = nullptr, I.to_all = nullptr;
  I.n = A.n;
  I.bs = block_size(A);
  const long nodes = A.nodes();
  const PetscInt N = static_cast<PetscInt>(I.bs * nodes);
  // Rows by whole particles: rank r of P owns particles [nodes r / P, nodes (r + 1) / P).
  PetscMPIInt rank = 0, size = 1;
  check(MPI_Comm_rank(PETSC_COMM_WORLD, &rank), "MPI_Comm_rank");
  check(MPI_Comm_size(PETSC_COMM_WORLD, &size), "MPI_Comm_size");
  const long p0 = nodes * rank / size, p1 = nodes * (rank + 1) / size;
  I.row0 = static_cast<PetscInt>(I.bs * p0), I.row1 = static_cast<PetscInt>(I.bs * p1);
  const PetscInt local = I.row1 - I.row0;

  I.pad.assign(A.n, 0);
  I.extra.clear();
  std::vector<long> node_of(A.n);
  for (long p = 0; p < nodes; ++p) {
    const int count = static_cast<int>(A.node_ptr[p + 1] - A.node_ptr[p]);
    std::vector<bool> used(I.bs, false);
    for (int k = 0; k < count; ++k) {
      const int s = slot(count, I.bs, k);
      I.pad[A.node_ptr[p] + k] = static_cast<PetscInt>(I.bs * p + s);
      node_of[A.node_ptr[p] + k] = p;
      used[s] = true;
    }
    for (int s = 0; s < I.bs; ++s)
      if (!used[s] && p >= p0 && p < p1) I.extra.push_back(static_cast<PetscInt>(I.bs * p + s));
  }

  // Exact preallocation of this rank's block rows from the node graph of the lower triangle:
  // full block rows for AIJ and BAIJ, the upper part (the lower one transposed) should
  // -mat_type sbaij be asked for; each split into the diagonal part (block columns this rank
  // owns too) and the off-diagonal part.
  const long mine = p1 - p0;
  std::vector<PetscInt> full_d(mine, 0), full_o(mine, 0), upper_d(mine, 0), upper_o(mine, 0);
  const auto in_range = [&](long q) { return q >= p0 && q < p1; };
  const auto count = [&](long row, long column, bool upper) {
    if (!in_range(row)) return;
    (in_range(column) ? full_d : full_o)[row - p0]++;
    if (upper) (in_range(column) ? upper_d : upper_o)[row - p0]++;
  };
  std::vector<long> mark(nodes, -1);
  for (long p = 0; p < nodes; ++p) {
    mark[p] = p; // the diagonal block always exists (padding lives there)
    count(p, p, true);
    for (long col = A.node_ptr[p]; col < A.node_ptr[p + 1]; ++col)
      for (long k = A.colptr[col]; k < A.colptr[col + 1]; ++k) {
        const long q = node_of[A.rowind[k]]; // q > p: the lower triangle
        if (mark[q] == p) continue;
        mark[q] = p;
        count(p, q, true);
        count(q, p, false);
      }
  }

  check(MatCreate(PETSC_COMM_WORLD, &I.M), "MatCreate");
  check(MatSetSizes(I.M, local, local, N, N), "MatSetSizes");
  check(MatSetBlockSize(I.M, I.bs), "MatSetBlockSize");
  // AIJ with the particle block size: PETSc 3.18's GAMG builds its graph only from AIJ
  // ("No method creategraph for Mat of type seqbaij"), and reads the block size from it.
  // -mat_type baij|sbaij still applies, for preconditioners that prefer blocks. MATAIJ is
  // SEQAIJ on one rank, MPIAIJ on several.
  check(MatSetType(I.M, MATAIJ), "MatSetType");
  check(MatSetFromOptions(I.M), "MatSetFromOptions");
  check(MatXAIJSetPreallocation(I.M, I.bs, full_d.data(), full_o.data(), upper_d.data(),
                                upper_o.data()),
        "preallocation");
  check(MatSetOption(I.M, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE), "MatSetOption");
  check(MatSetOption(I.M, MAT_NO_OFF_PROC_ENTRIES, PETSC_TRUE), "MatSetOption");
  PetscBool sbaij = PETSC_FALSE;
  check(PetscObjectTypeCompareAny(reinterpret_cast<PetscObject>(I.M), &sbaij, MATSEQSBAIJ, MATSBAIJ,
                                  MATMPISBAIJ, ""),
        "MatGetType");
  if (sbaij) check(MatSetOption(I.M, MAT_IGNORE_LOWER_TRIANGULAR, PETSC_TRUE), "MatSetOption");
  check(MatSetOption(I.M, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption");
  check(MatSetOption(I.M, MAT_SYMMETRY_ETERNAL, PETSC_TRUE), "MatSetOption");

  // GAMG builds its coarse spaces from these; they must be orthonormal for MatNullSpaceCreate.
  // Every rank orthonormalises the whole (replicated) vectors and keeps its own rows.
  const auto modes = rigid_body_modes(A);
  std::vector<std::vector<double>> basis;
  for (const auto& m : modes) {
    std::vector<double> v(N, 0.0);
    for (long i = 0; i < A.n; ++i)
      v[I.pad[i]] = m[i];
    for (const auto& u : basis) {
      double d = 0;
      for (PetscInt i = 0; i < N; ++i)
        d += u[i] * v[i];
      for (PetscInt i = 0; i < N; ++i)
        v[i] -= d * u[i];
    }
    double s = 0;
    for (double a : v)
      s += a * a;
    s = std::sqrt(s);
    if (s < 1e-12) continue; // e.g. no rotation to speak of in a one-particle model
    for (double& a : v)
      a /= s;
    basis.push_back(std::move(v));
  }
  std::vector<Vec> vecs(basis.size());
  for (std::size_t k = 0; k < basis.size(); ++k) {
    check(VecCreateMPI(PETSC_COMM_WORLD, local, N, &vecs[k]), "VecCreateMPI");
    PetscScalar* a = nullptr;
    check(VecGetArray(vecs[k], &a), "VecGetArray");
    std::copy(basis[k].begin() + I.row0, basis[k].begin() + I.row1, a);
    check(VecRestoreArray(vecs[k], &a), "VecRestoreArray");
  }
  MatNullSpace nsp = nullptr;
  check(MatNullSpaceCreate(PETSC_COMM_WORLD, PETSC_FALSE, static_cast<PetscInt>(vecs.size()),
                           vecs.data(), &nsp),
        "MatNullSpaceCreate");
  check(MatSetNearNullSpace(I.M, nsp), "MatSetNearNullSpace");
  check(MatNullSpaceDestroy(&nsp), "MatNullSpaceDestroy");
  for (auto& v : vecs)
    check(VecDestroy(&v), "VecDestroy");

  check(MatCreateVecs(I.M, &I.x, &I.b), "MatCreateVecs");
  check(VecDuplicate(I.b, &I.r), "VecDuplicate");
  check(VecScatterCreateToAll(I.x, &I.to_all, &I.x_all), "VecScatterCreateToAll");

  check(KSPCreate(PETSC_COMM_WORLD, &I.ksp), "KSPCreate");
  check(KSPSetType(I.ksp, KSPCG), "KSPSetType");
  PC pc = nullptr;
  check(KSPGetPC(I.ksp, &pc), "KSPGetPC");
  check(PCSetType(pc, PCGAMG), "PCSetType");
  check(KSPSetTolerances(I.ksp, 1e-10, PETSC_DEFAULT, PETSC_DEFAULT, 10000), "KSPSetTolerances");
  check(KSPSetFromOptions(I.ksp), "KSPSetFromOptions");
  // CG's default test is on the preconditioned residual, whose size depends on the
  // preconditioner; the true residual makes rtol mean ||b - A x|| <= rtol ||b||.
  PetscBool is_cg = PETSC_FALSE, norm_given = PETSC_FALSE;
  check(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(I.ksp), KSPCG, &is_cg), "KSPGetType");
  check(PetscOptionsHasName(nullptr, nullptr, "-ksp_norm_type", &norm_given), "options");
  if (is_cg && !norm_given)
    check(KSPSetNormType(I.ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");

  KSPType kt = nullptr;
  PCType pt = nullptr;
  KSPGetType(I.ksp, &kt);
  PCGetType(pc, &pt);
  stats_.ordering = std::string(kt ? kt : "?") + "+" + (pt ? pt : "?");
  stats_.analyse_seconds = since(t0);
  ++stats_.analyses;
  remember_pattern(A);
}

void PetscSolver::factor(const SymmetricMatrix& A, double shift) {
  const auto t0 = Clock::now();
  auto& I = *impl_;
  if (!I.M || A.n != I.n) throw std::logic_error("PetscSolver::factor before analyse");
  check(MatZeroEntries(I.M), "MatZeroEntries");
  std::vector<PetscInt> rows;
  std::vector<PetscScalar> vals;
  double diag_sum = 0;
  // Every rank holds the whole K but inserts only the rows it owns: the lower triangle's entries
  // of a column in its rows, and the column as a row (the upper triangle) if it owns that row.
  std::vector<PetscInt> own_rows;
  std::vector<PetscScalar> own_vals;
  for (long col = 0; col < A.n; ++col) {
    const long k0 = A.colptr[col], k1 = A.colptr[col + 1];
    rows.clear(), vals.clear(), own_rows.clear(), own_vals.clear();
    for (long k = k0; k < k1; ++k) {
      const PetscInt row = I.pad[A.rowind[k]];
      const bool diag = A.rowind[k] == col;
      const double v = A.values[k] + (diag ? shift : 0.0);
      if (diag) diag_sum += std::abs(A.values[k]);
      if (I.owns(row)) own_rows.push_back(row), own_vals.push_back(v);
      if (!diag) rows.push_back(row), vals.push_back(v);
    }
    const PetscInt c = I.pad[col];
    if (!own_rows.empty())
      check(MatSetValues(I.M, static_cast<PetscInt>(own_rows.size()), own_rows.data(), 1, &c,
                         own_vals.data(), INSERT_VALUES),
            "MatSetValues");
    // The upper triangle: the same column as a row, less the diagonal.
    if (!rows.empty() && I.owns(c))
      check(MatSetValues(I.M, 1, &c, static_cast<PetscInt>(rows.size()), rows.data(), vals.data(),
                         INSERT_VALUES),
            "MatSetValues");
  }
  // Padding rows get a typical diagonal, which keeps them inside the spectrum.
  I.padding_diagonal = A.n ? diag_sum / static_cast<double>(A.n) : 1.0;
  if (I.padding_diagonal == 0) I.padding_diagonal = 1;
  for (PetscInt e : I.extra)
    check(MatSetValue(I.M, e, e, I.padding_diagonal + shift, INSERT_VALUES), "MatSetValue");
  check(MatAssemblyBegin(I.M, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(I.M, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  check(KSPSetOperators(I.ksp, I.M, I.M), "KSPSetOperators");
  check(KSPSetUp(I.ksp), "KSPSetUp");
  PC pc = nullptr;
  check(KSPGetPC(I.ksp, &pc), "KSPGetPC");
  PCFailedReason why = PC_NOERROR;
  check(PCGetFailedReason(pc, &why), "PCGetFailedReason");
  if (why != PC_NOERROR)
    throw SingularSystem(std::string("PETSc preconditioner set-up failed: ") + PCFailedReasons[why],
                         -1);
  stats_.factor_seconds = since(t0);
}

std::vector<double> PetscSolver::solve(const std::vector<double>& rhs) {
  const auto t0 = Clock::now();
  auto& I = *impl_;
  if (!I.ksp) throw std::logic_error("PetscSolver::solve before analyse/factor");
  if (static_cast<long>(rhs.size()) != I.n)
    throw std::invalid_argument("PetscSolver::solve: right-hand side of the wrong size");
  PetscScalar* a = nullptr;
  check(VecSet(I.b, 0.0), "VecSet");
  check(VecGetArray(I.b, &a), "VecGetArray");
  for (long i = 0; i < I.n; ++i)
    if (I.owns(I.pad[i])) a[I.pad[i] - I.row0] = rhs[i];
  check(VecRestoreArray(I.b, &a), "VecRestoreArray");
  check(KSPSolve(I.ksp, I.b, I.x), "KSPSolve");
  KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
  PetscInt its = 0;
  check(KSPGetConvergedReason(I.ksp, &reason), "KSPGetConvergedReason");
  check(KSPGetIterationNumber(I.ksp, &its), "KSPGetIterationNumber");
  // The true residual, whatever norm the KSP tested (preonly tests none).
  PetscReal rn = 0, bn = 0;
  check(MatMult(I.M, I.x, I.r), "MatMult");
  check(VecAYPX(I.r, -1.0, I.b), "VecAYPX");
  check(VecNorm(I.r, NORM_2, &rn), "VecNorm");
  check(VecNorm(I.b, NORM_2, &bn), "VecNorm");
  stats_.iterations = static_cast<int>(its);
  stats_.residual = bn > 0 ? rn / bn : rn;
  stats_.solve_seconds = since(t0);
  if (reason < 0) {
    const std::string msg = std::string("PETSc KSP did not converge: ") +
                            KSPConvergedReasons[reason] + " after " + std::to_string(its) +
                            " iterations, ||r||/||b|| = " + std::to_string(stats_.residual);
    // Breakdowns mean an indefinite (singular) operator or preconditioner: a mechanism.
    if (reason == KSP_DIVERGED_BREAKDOWN || reason == KSP_DIVERGED_INDEFINITE_PC ||
        reason == KSP_DIVERGED_INDEFINITE_MAT || reason == KSP_DIVERGED_PC_FAILED ||
        reason == KSP_DIVERGED_BREAKDOWN_BICG)
      throw SingularSystem(msg, -1);
    throw std::runtime_error(msg);
  }
  std::vector<double> out(I.n);
  // The whole solution on every rank, so that everything after the solve stays as it is.
  check(VecScatterBegin(I.to_all, I.x, I.x_all, INSERT_VALUES, SCATTER_FORWARD), "VecScatter");
  check(VecScatterEnd(I.to_all, I.x, I.x_all, INSERT_VALUES, SCATTER_FORWARD), "VecScatter");
  const PetscScalar* xa = nullptr;
  check(VecGetArrayRead(I.x_all, &xa), "VecGetArrayRead");
  for (long i = 0; i < I.n; ++i)
    out[i] = xa[I.pad[i]];
  check(VecRestoreArrayRead(I.x_all, &xa), "VecRestoreArrayRead");
  return out;
}

} // namespace bdem
