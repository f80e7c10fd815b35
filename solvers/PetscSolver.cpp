#include "solvers/PetscSolver.hpp"

#include <petscao.h>
#include <petscksp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "assembly/BlockRows.hpp"
#include "model/spatial_order.hpp"
#include "solvers/particle_multigrid.hpp"
#include "parallel/petsc_check.hpp"

namespace bdem {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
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
  Vec x_all = nullptr;         ///< the whole solution, on every rank (a whole model on P ranks)
  VecScatter to_all = nullptr; ///< x -> x_all
  Vec x_ghost = nullptr;       ///< a part's ghost values (a distributed model)
  VecScatter to_ghosts = nullptr;
  std::vector<PetscInt> ghost_blocks; ///< PETSc block of each ghost, in local order
  bool part = false;                  ///< built for a rank's part of a distributed model
  PetscInt global_blocks = 0;         ///< particle blocks over all ranks
  std::vector<PetscInt> source;       ///< a part's unknown -> x's local array, or the ghosts'
  PetscInt row0 = 0, row1 = 0;        ///< PETSc rows this rank owns: whole particle blocks
  int bs = 1;
  long n = 0;                  ///< real unknowns
  std::vector<PetscInt> pad;   ///< real unknown -> PETSc row
  std::vector<PetscInt> extra; ///< PETSc rows that are padding
  double padding_diagonal = 1;
  // factor_model(): this rank's block rows (the local particle of each, in row order), every local
  // particle's PETSc block, and what the structure was built for.
  std::vector<std::int32_t> mine;
  std::vector<PetscInt> pos;
  bool from_model = false;
  std::uint64_t model_key = 0;
  bool particle_mg = false; ///< the default preconditioner: set_up_particle_multigrid
  ParticleMultigridInfo mg_info;
  std::vector<long> block_id;   ///< factor_model: each local block's particle, in the model's ids
  bool options_checked = false; ///< the unused-option check ran (after the first solve)

  void release() {
    if (petsc_alive()) { // else PETSc finished first (at exit): its memory went with it
      if (ksp) KSPDestroy(&ksp);
      if (M) MatDestroy(&M);
      if (x) VecDestroy(&x);
      if (b) VecDestroy(&b);
      if (r) VecDestroy(&r);
      if (to_all) VecScatterDestroy(&to_all);
      if (x_all) VecDestroy(&x_all);
      if (to_ghosts) VecScatterDestroy(&to_ghosts);
      if (x_ghost) VecDestroy(&x_ghost);
    }
    ksp = nullptr, M = nullptr, x = b = r = x_all = x_ghost = nullptr;
    to_all = to_ghosts = nullptr;
    part = false;
    from_model = false;
  }
  bool owns(PetscInt row) const { return row >= row0 && row < row1; }
  ~Impl() { release(); }

  /// Whole particle blocks per rank: rank r of P owns block rows [nodes r / P, nodes (r + 1) / P).
  void split_rows(long nodes) {
    PetscMPIInt rank = 0, size = 1;
    petsc_check(MPI_Comm_rank(PETSC_COMM_WORLD, &rank), "MPI_Comm_rank");
    petsc_check(MPI_Comm_size(PETSC_COMM_WORLD, &size), "MPI_Comm_size");
    row0 = static_cast<PetscInt>(bs * (nodes * rank / size));
    row1 = static_cast<PetscInt>(bs * (nodes * (rank + 1) / size));
  }

  /// factor_model's numbering of the particle blocks. A whole model (held by every rank): the
  /// Hilbert curve through all particles, cut into one contiguous run per rank. A rank's part
  /// (cut_part, lattice_part): its owned particles, in the part's order (a compact patch), follow
  /// the lower ranks' ones, and the ghosts' blocks are asked of their owners through a PETSc
  /// application ordering.
  void number_blocks(const Model& m) {
    const long nodes = static_cast<long>(m.particles.size());
    part = m.part.active();
    pos.assign(nodes, 0);
    mine.clear();
    if (!part) {
      global_blocks = static_cast<PetscInt>(nodes);
      split_rows(nodes);
      const std::vector<std::int32_t> order = hilbert_order(m.particles);
      for (long t = 0; t < nodes; ++t)
        pos[order[t]] = static_cast<PetscInt>(t);
      mine.assign(order.begin() + row0 / bs, order.begin() + row1 / bs);
      return;
    }
    const auto owned = static_cast<PetscInt>(m.part.owned);
    PetscInt first = 0, total = 0;
    petsc_check(MPI_Exscan(&owned, &first, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD), "MPI_Exscan");
    petsc_check(MPI_Allreduce(&owned, &total, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD),
                "MPI_Allreduce");
    PetscMPIInt rank = 0;
    petsc_check(MPI_Comm_rank(PETSC_COMM_WORLD, &rank), "MPI_Comm_rank");
    if (rank == 0) first = 0; // MPI_Exscan leaves rank 0's result undefined
    global_blocks = total;
    row0 = bs * first, row1 = bs * (first + owned);
    std::vector<PetscInt> app(owned), petsc(owned);
    for (PetscInt k = 0; k < owned; ++k) {
      mine.push_back(static_cast<std::int32_t>(k));
      pos[k] = first + k;
      app[k] = static_cast<PetscInt>(m.part.global_id[k]);
      petsc[k] = first + k;
    }
    ghost_blocks.assign(m.part.global_id.begin() + owned, m.part.global_id.end());
    AO ao = nullptr;
    petsc_check(AOCreateMemoryScalable(PETSC_COMM_WORLD, owned, app.data(), petsc.data(), &ao),
                "AOCreateMemoryScalable");
    petsc_check(
        AOApplicationToPetsc(ao, static_cast<PetscInt>(ghost_blocks.size()), ghost_blocks.data()),
        "AOApplicationToPetsc");
    petsc_check(AODestroy(&ao), "AODestroy");
    for (std::size_t g = 0; g < ghost_blocks.size(); ++g)
      pos[owned + g] = ghost_blocks[g];
  }

  /// The matrix, exactly preallocated from block counts per owned block row: full rows for AIJ
  /// and BAIJ (d: block columns this rank owns too, o: the others), the upper triangle's for
  /// -mat_type sbaij.
  void create_matrix(PetscInt N, const std::vector<PetscInt>& full_d,
                     const std::vector<PetscInt>& full_o, const std::vector<PetscInt>& upper_d,
                     const std::vector<PetscInt>& upper_o) {
    const PetscInt local = row1 - row0;
    petsc_check(MatCreate(PETSC_COMM_WORLD, &M), "MatCreate");
    petsc_check(MatSetSizes(M, local, local, N, N), "MatSetSizes");
    petsc_check(MatSetBlockSize(M, bs), "MatSetBlockSize");
    // AIJ with the particle block size: PETSc 3.18's GAMG builds its graph only from AIJ
    // ("No method creategraph for Mat of type seqbaij"), and reads the block size from it.
    // -mat_type baij|sbaij still applies, for preconditioners that prefer blocks. MATAIJ is
    // SEQAIJ on one rank, MPIAIJ on several.
    petsc_check(MatSetType(M, MATAIJ), "MatSetType");
    petsc_check(MatSetFromOptions(M), "MatSetFromOptions");
    petsc_check(MatXAIJSetPreallocation(M, bs, full_d.data(), full_o.data(), upper_d.data(),
                                        upper_o.data()),
                "preallocation");
    petsc_check(MatSetOption(M, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE), "MatSetOption");
    petsc_check(MatSetOption(M, MAT_NO_OFF_PROC_ENTRIES, PETSC_TRUE), "MatSetOption");
    PetscBool sbaij = PETSC_FALSE;
    petsc_check(PetscObjectTypeCompareAny(reinterpret_cast<PetscObject>(M), &sbaij, MATSEQSBAIJ,
                                          MATSBAIJ, MATMPISBAIJ, ""),
                "MatGetType");
    if (sbaij)
      petsc_check(MatSetOption(M, MAT_IGNORE_LOWER_TRIANGULAR, PETSC_TRUE), "MatSetOption");
    petsc_check(MatSetOption(M, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption");
    petsc_check(MatSetOption(M, MAT_SYMMETRY_ETERNAL, PETSC_TRUE), "MatSetOption");
  }

  /// The multigrid builds its coarse spaces from the near-null space; `local` holds this rank's
  /// rows of each mode.
  void set_near_null_space(const std::vector<std::vector<double>>& local) {
    std::vector<Vec> vecs;
    for (const auto& m : local) {
      Vec v = nullptr;
      petsc_check(VecCreateMPI(PETSC_COMM_WORLD, row1 - row0, PETSC_DETERMINE, &v), "VecCreateMPI");
      PetscScalar* a = nullptr;
      petsc_check(VecGetArray(v, &a), "VecGetArray");
      std::copy(m.begin(), m.end(), a);
      petsc_check(VecRestoreArray(v, &a), "VecRestoreArray");
      vecs.push_back(v);
    }
    MatNullSpace nsp = orthonormal_null_space(PETSC_COMM_WORLD, vecs);
    petsc_check(MatSetNearNullSpace(M, nsp), "MatSetNearNullSpace");
    petsc_check(MatNullSpaceDestroy(&nsp), "MatNullSpaceDestroy");
  }

  /// Vectors, the gather of the solution, and the KSP with our defaults under the user's options.
  std::string create_solver() {
    petsc_check(MatCreateVecs(M, &x, &b), "MatCreateVecs");
    petsc_check(VecDuplicate(b, &r), "VecDuplicate");
    PetscMPIInt size = 1;
    petsc_check(MPI_Comm_size(PETSC_COMM_WORLD, &size), "MPI_Comm_size");
    if (part) { // a part needs its ghosts' values only
      IS from = nullptr;
      petsc_check(ISCreateBlock(PETSC_COMM_SELF, bs, static_cast<PetscInt>(ghost_blocks.size()),
                                ghost_blocks.data(), PETSC_COPY_VALUES, &from),
                  "ISCreateBlock");
      petsc_check(
          VecCreateSeq(PETSC_COMM_SELF, bs * static_cast<PetscInt>(ghost_blocks.size()), &x_ghost),
          "VecCreateSeq");
      petsc_check(VecScatterCreate(x, from, x_ghost, nullptr, &to_ghosts), "VecScatterCreate");
      petsc_check(ISDestroy(&from), "ISDestroy");
    } else if (size > 1) { // one rank holds the whole solution in x already
      petsc_check(VecScatterCreateToAll(x, &to_all, &x_all), "VecScatterCreateToAll");
    }
    petsc_check(KSPCreate(PETSC_COMM_WORLD, &ksp), "KSPCreate");
    petsc_check(KSPSetType(ksp, KSPCG), "KSPSetType");
    PC pc = nullptr;
    petsc_check(KSPGetPC(ksp, &pc), "KSPGetPC");
    petsc_check(PCSetType(pc, PCGAMG), "PCSetType");
    petsc_check(KSPSetTolerances(ksp, 1e-10, PETSC_DEFAULT, PETSC_DEFAULT, 10000),
                "KSPSetTolerances");
    petsc_check(KSPSetFromOptions(ksp), "KSPSetFromOptions");
    // CG's default test is on the preconditioned residual, whose size depends on the
    // preconditioner; the true residual makes rtol mean ||b - A x|| <= rtol ||b||.
    PetscBool is_cg = PETSC_FALSE, norm_given = PETSC_FALSE;
    petsc_check(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(ksp), KSPCG, &is_cg),
                "KSPGetType");
    petsc_check(PetscOptionsHasName(nullptr, nullptr, "-ksp_norm_type", &norm_given), "options");
    if (is_cg && !norm_given)
      petsc_check(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
    KSPType kt = nullptr;
    PCType pt = nullptr;
    KSPGetType(ksp, &kt);
    PCGetType(pc, &pt);
    // Our default preconditioner replaces GAMG's finest level by set_up_particle_multigrid's,
    // unless -pc_type names one (-pc_type gamg: GAMG on every level) or -bdem_particle_mg 0.
    PetscBool pc_given = PETSC_FALSE, is_gamg = PETSC_FALSE, want = PETSC_TRUE;
    petsc_check(PetscOptionsHasName(nullptr, nullptr, "-pc_type", &pc_given), "options");
    petsc_check(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCGAMG, &is_gamg),
                "PCGetType");
    petsc_check(PetscOptionsGetBool(nullptr, nullptr, "-bdem_particle_mg", &want, nullptr),
                "options");
    particle_mg = is_gamg && !pc_given && want;
    return std::string(kt ? kt : "?") + "+" + (particle_mg ? "mg/gamg" : pt ? pt : "?");
  }

  /// After the values are in: padding rows get `padding_diagonal` (typical of the real
  /// diagonal, which keeps them inside the spectrum), then assembly and the preconditioner.
  void set_up(double shift) {
    for (PetscInt e : extra)
      petsc_check(MatSetValue(M, e, e, padding_diagonal + shift, ADD_VALUES), "MatSetValue");
    petsc_check(MatAssemblyBegin(M, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
    petsc_check(MatAssemblyEnd(M, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
    petsc_check(KSPSetOperators(ksp, M, M), "KSPSetOperators");
    if (particle_mg) {
      // A fresh PCMG every time: the levels are built for this matrix's values.
      PC pc = nullptr;
      petsc_check(KSPGetPC(ksp, &pc), "KSPGetPC");
      petsc_check(PCSetType(pc, PCNONE), "PCSetType");
      mg_info = set_up_particle_multigrid(ksp, M);
    }
    petsc_check(KSPSetUp(ksp), "KSPSetUp");
    PC pc = nullptr;
    petsc_check(KSPGetPC(ksp, &pc), "KSPGetPC");
    // A set-up can fail on some ranks only (a zero pivot in one rank's block); every rank must
    // take the same branch, or the collective fallback that follows would hang. PETSc 3.18 has
    // no PCReduceFailedReason, so the reasons are reduced here: any failure wins.
    PCFailedReason local = PC_NOERROR;
    petsc_check(PCGetFailedReasonRank(pc, &local), "PCGetFailedReasonRank");
    int mine[2] = {static_cast<int>(local), -static_cast<int>(local)}, all[2] = {0, 0};
    MPI_Allreduce(mine, all, 2, MPI_INT, MPI_MAX,
                  PetscObjectComm(reinterpret_cast<PetscObject>(pc)));
    const PCFailedReason why = static_cast<PCFailedReason>(all[0] != PC_NOERROR ? all[0] : -all[1]);
    if (why != PC_NOERROR)
      throw SingularSystem(
          std::string("PETSc preconditioner set-up failed: ") + PCFailedReasons[why], -1);
  }
};

namespace {
/// Ids of the whole model, from every rank, ascending.
std::vector<long> gather_ids(const std::vector<long>& mine) {
  PetscMPIInt size = 1;
  petsc_check(MPI_Comm_size(PETSC_COMM_WORLD, &size), "MPI_Comm_size");
  const int n = static_cast<int>(mine.size());
  std::vector<int> count(size), start(size + 1, 0);
  petsc_check(MPI_Allgather(&n, 1, MPI_INT, count.data(), 1, MPI_INT, PETSC_COMM_WORLD),
              "MPI_Allgather");
  for (int r = 0; r < size; ++r)
    start[r + 1] = start[r] + count[r];
  std::vector<long long> send(mine.begin(), mine.end()), all(start[size]);
  petsc_check(MPI_Allgatherv(send.data(), n, MPI_LONG_LONG, all.data(), count.data(), start.data(),
                             MPI_LONG_LONG, PETSC_COMM_WORLD),
              "MPI_Allgatherv");
  std::vector<long> ids(all.begin(), all.end());
  std::sort(ids.begin(), ids.end());
  return ids;
}

// A value in [-1, 1] for an unknown, from its particle's id and component only: the probe starts
// from the same vector on any number of ranks and in any numbering.
double start_value(long id, int component) {
  std::uint64_t h = static_cast<std::uint64_t>(id) * 3 + static_cast<std::uint64_t>(component);
  h += 0x9e3779b97f4a7c15ull; // splitmix64
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  h ^= h >> 31;
  return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;
}

} // namespace

// The mechanism check of a model's matrix (factor_model), with the preconditioner already set
// up for it. Conjugate gradients on K y = 0 from a start y0 with a component along every
// unknown: every vector CG adds lies in M^-1 range(K) (M the preconditioner), which is
// M-orthogonal to the null space of K, so y keeps y0's null-space component and loses the rest
// as fast as a solve would. A nonsingular K leaves y ~ the reduction asked for; a mechanism
// leaves its share of y0, a null vector whose large entries are the particles it moves. The
// solve itself cannot show this: with a load that does no work on the mechanism (consistent),
// CG converges to one of the equilibria and its Lanczos estimates never see the zero
// eigenvalue (the Krylov space is M-orthogonal to it).
struct PetscSolver::Probe {
  // The start's share of a mechanism that moves m of n unknowns is about sqrt(m / n), and a
  // nonsingular K leaves about the reduction asked for (a few times it at most): the check
  // reduces ||M^-1 K y|| by 0.01 / sqrt(n) and looks closer above 0.1 / sqrt(n), which a
  // mechanism of one unknown's share still passes, ten times above what is left otherwise.
  static constexpr double check_share = 0.01, flag_share = 0.1;
  static constexpr double confirm_rtol = 1e-13;
  static constexpr double null_rayleigh = 1e-11; ///< as diagnose_mechanism's
  Impl& I;
  Vec y = nullptr, sd = nullptr, w = nullptr; ///< y; sqrt(diag K) (1 on padding); work
  KSP kp = nullptr;
  int iterations = 0;

  explicit Probe(Impl& impl) : I(impl) {
    petsc_check(VecDuplicate(I.x, &y), "VecDuplicate");
    petsc_check(VecDuplicate(I.x, &sd), "VecDuplicate");
    petsc_check(VecDuplicate(I.x, &w), "VecDuplicate");
    petsc_check(MatGetDiagonal(I.M, sd), "MatGetDiagonal");
    PetscScalar *d = nullptr, *a = nullptr;
    petsc_check(VecGetArray(sd, &d), "VecGetArray");
    petsc_check(VecGetArray(y, &a), "VecGetArray");
    const PetscInt local = I.row1 - I.row0;
    std::vector<char> padding(local, 0);
    for (PetscInt e : I.extra)
      padding[e - I.row0] = 1;
    for (PetscInt i = 0; i < local; ++i) {
      d[i] = padding[i] || !(d[i] > 0) ? 1.0 : std::sqrt(d[i]);
      const long id = I.block_id[i / I.bs];
      a[i] = padding[i] ? 0.0 : start_value(id, static_cast<int>(i % I.bs)) / d[i];
    }
    petsc_check(VecRestoreArray(y, &a), "VecRestoreArray");
    petsc_check(VecRestoreArray(sd, &d), "VecRestoreArray");
    // Its own KSP on the solve's preconditioner (shared, not set up again), under a prefix of
    // its own so that the user's -ksp_* options (and monitors) are not applied to it.
    petsc_check(KSPCreate(PETSC_COMM_WORLD, &kp), "KSPCreate");
    petsc_check(KSPSetOptionsPrefix(kp, "bdem_probe_"), "KSPSetOptionsPrefix");
    petsc_check(KSPSetType(kp, KSPCG), "KSPSetType");
    PC pc = nullptr;
    petsc_check(KSPGetPC(I.ksp, &pc), "KSPGetPC");
    petsc_check(KSPSetPC(kp, pc), "KSPSetPC");
    petsc_check(KSPSetNormType(kp, KSP_NORM_PRECONDITIONED), "KSPSetNormType");
    petsc_check(KSPSetInitialGuessNonzero(kp, PETSC_TRUE), "KSPSetInitialGuessNonzero");
    petsc_check(KSPConvergedDefaultSetUIRNorm(kp), "KSPConvergedDefaultSetUIRNorm");
    petsc_check(VecSet(I.b, 0.0), "VecSet");
  }
  ~Probe() {
    if (kp) KSPDestroy(&kp);
    if (y) VecDestroy(&y);
    if (sd) VecDestroy(&sd);
    if (w) VecDestroy(&w);
  }
  Probe(const Probe&) = delete;
  Probe& operator=(const Probe&) = delete;

  double d_norm(Vec v) {
    PetscReal n = 0;
    petsc_check(VecPointwiseMult(w, v, sd), "VecPointwiseMult");
    petsc_check(VecNorm(w, NORM_2, &n), "VecNorm");
    return n;
  }
  /// Iterates until ||M^-1 K y|| falls by rtol (or max_it); returns ||y||_D over its start.
  double run(double rtol, PetscInt max_it) {
    const double before = d_norm(y);
    petsc_check(KSPSetTolerances(kp, rtol, 0.0, PETSC_DEFAULT, max_it), "KSPSetTolerances");
    petsc_check(KSPSolve(kp, I.b, y), "KSPSolve");
    PetscInt its = 0;
    petsc_check(KSPGetIterationNumber(kp, &its), "KSPGetIterationNumber");
    iterations += static_cast<int>(its);
    return before > 0 ? d_norm(y) / before : 0.0;
  }
  /// The particles y moves, if y is a null vector of the scaled matrix (Rayleigh quotient
  /// y^T K y / y^T D y below null_rayleigh); none otherwise.
  std::vector<long> moved() {
    PetscReal yky = 0, ydy = 0;
    petsc_check(MatMult(I.M, y, w), "MatMult");
    petsc_check(VecDot(w, y, &yky), "VecDot");
    ydy = d_norm(y);
    ydy *= ydy;
    if (!(ydy > 0) || !(yky < null_rayleigh * ydy)) return {};
    petsc_check(VecPointwiseMult(w, y, sd), "VecPointwiseMult");
    PetscReal most = 0;
    petsc_check(VecNorm(w, NORM_INFINITY, &most), "VecNorm");
    const PetscScalar* a = nullptr;
    petsc_check(VecGetArrayRead(w, &a), "VecGetArrayRead");
    std::vector<long> mine;
    const PetscInt local = I.row1 - I.row0;
    for (PetscInt i = 0; i < local; i += I.bs) {
      double amp = 0;
      for (int c = 0; c < I.bs; ++c)
        amp = std::max(amp, std::abs(a[i + c]));
      if (amp > 1e-3 * most) mine.push_back(I.block_id[i / I.bs]);
    }
    petsc_check(VecRestoreArrayRead(w, &a), "VecRestoreArrayRead");
    return gather_ids(mine);
  }
};

namespace {
std::string count_of(std::size_t n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}
} // namespace

void PetscSolver::check_for_mechanism() {
  auto& I = *impl_;
  stats_.probe_iterations = 0;
  PetscBool on = PETSC_TRUE;
  petsc_check(PetscOptionsGetBool(nullptr, nullptr, "-bdem_mechanism_check", &on, nullptr),
              "options");
  if (!on) return; // the user's call: the answer is then not checked for uniqueness
  Probe p(I);
  // As many iterations as a solve at most, twice over: a preconditioner that needs more (a
  // weak one given by the user) only sends the check to the closer look.
  PetscInt n = 0;
  petsc_check(MatGetSize(I.M, &n, nullptr), "MatGetSize");
  const double root = std::sqrt(static_cast<double>(std::max<PetscInt>(n, 1)));
  const double left = p.run(std::min(1e-3, Probe::check_share / root), 200);
  stats_.probe_iterations = p.iterations;
  if (!(left > Probe::flag_share / root)) return;
  p.run(Probe::confirm_rtol, 2000);
  stats_.probe_iterations = p.iterations;
  const std::vector<long> ids = p.moved();
  if (ids.empty()) return; // a slow preconditioner, not a mechanism
  throw SingularSystem("the stiffness matrix has a null space: " +
                           count_of(ids.size(), "particle") + " move without deforming anything",
                       -1, ids);
}

PetscSolver::PetscSolver() : impl_(std::make_unique<Impl>()) {
  petsc_ensure_initialized();
}
PetscSolver::~PetscSolver() = default;

void PetscSolver::analyse(const SymmetricMatrix& A) {
  const auto t0 = Clock::now();
  auto& I = *impl_;
  I.release();
  I.n = A.n;
  I.bs = block_size(A);
  const long nodes = A.nodes();
  const PetscInt N = static_cast<PetscInt>(I.bs * nodes);
  I.split_rows(nodes);
  const long p0 = I.row0 / I.bs, p1 = I.row1 / I.bs;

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

  // Block counts of this rank's rows from the node graph of the lower triangle.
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
  I.create_matrix(N, full_d, full_o, upper_d, upper_o);

  const auto modes = rigid_body_modes(A);
  std::vector<std::vector<double>> local(modes.size(), std::vector<double>(I.row1 - I.row0, 0.0));
  for (std::size_t m = 0; m < modes.size(); ++m)
    for (long i = 0; i < A.n; ++i)
      if (I.owns(I.pad[i])) local[m][I.pad[i] - I.row0] = modes[m][i];
  I.set_near_null_space(local);
  stats_.ordering = I.create_solver();
  stats_.analyse_seconds = since(t0);
  ++stats_.analyses;
  remember_pattern(A);
}

void PetscSolver::factor(const SymmetricMatrix& A, double shift) {
  const auto t0 = Clock::now();
  auto& I = *impl_;
  if (!I.M || A.n != I.n || I.from_model)
    throw std::logic_error("PetscSolver::factor before analyse");
  petsc_check(MatZeroEntries(I.M), "MatZeroEntries");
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
      petsc_check(MatSetValues(I.M, static_cast<PetscInt>(own_rows.size()), own_rows.data(), 1, &c,
                               own_vals.data(), ADD_VALUES),
                  "MatSetValues");
    // The upper triangle: the same column as a row, less the diagonal.
    if (!rows.empty() && I.owns(c))
      petsc_check(MatSetValues(I.M, 1, &c, static_cast<PetscInt>(rows.size()), rows.data(),
                               vals.data(), ADD_VALUES),
                  "MatSetValues");
  }
  I.padding_diagonal = A.n ? diag_sum / static_cast<double>(A.n) : 1.0;
  if (I.padding_diagonal == 0) I.padding_diagonal = 1;
  I.set_up(shift);
  stats_.factor_seconds = since(t0);
  note_multigrid();
}

// A misspelt option (-ksp_rtoll) or one for a component not in use (-pc_factor_* without a
// factorisation) would otherwise be ignored without a word: the run would not be the one asked
// for. -options_left false (PETSc's own switch for its report at exit) makes them warnings.
void PetscSolver::refuse_unused_options() {
  const std::vector<std::string> unused = petsc_unused_options();
  if (unused.empty()) return;
  PetscBool strict = PETSC_TRUE, given = PETSC_FALSE;
  petsc_check(PetscOptionsGetBool(nullptr, nullptr, "-options_left", &strict, &given), "options");
  std::string list;
  for (const auto& o : unused)
    list += (list.empty() ? "" : ", ") + o;
  const std::string msg = "PETSc never used " + count_of(unused.size(), "option") + ": " + list +
                          " (misspelt, or for a solver part not in use; -help lists them)";
  if (given && !strict) {
    PetscMPIInt rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (rank == 0) std::fprintf(stderr, "bdem: warning: %s\n", msg.c_str());
    return;
  }
  throw SolverOptionError(msg);
}

void PetscSolver::note_multigrid() {
  const auto& I = *impl_;
  stats_.mg_aggregates = I.particle_mg ? I.mg_info.aggregates : 0;
  stats_.mg_coarse_rows = I.particle_mg ? I.mg_info.coarse_rows : 0;
  stats_.mg_dropped_columns = I.particle_mg ? I.mg_info.dropped_columns : 0;
}

namespace {
// What the structure built by factor_model depends on: the particles (their order along the
// curve and the rigid-body modes), the bond graph, the unknowns and the wall contacts.
std::uint64_t model_key(const Model& m, const DofMap& dofs) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](std::uint64_t v) {
    for (int k = 0; k < 8; ++k, v >>= 8)
      h = (h ^ (v & 0xff)) * 1099511628211ull;
  };
  const auto mixd = [&mix](double d) {
    std::uint64_t v = 0;
    std::memcpy(&v, &d, sizeof v);
    mix(v);
  };
  mix(m.particles.size());
  for (std::size_t p = 0; p < m.particles.size(); ++p) {
    mixd(m.particles.x[p]), mixd(m.particles.y[p]);
    mix((dofs.active(p, 0) ? 1 : 0) | (dofs.active(p, 1) ? 2 : 0) | (dofs.active(p, 2) ? 4 : 0));
  }
  mix(m.bonds.size());
  for (std::size_t b = 0; b < m.bonds.size(); ++b)
    mix((static_cast<std::uint64_t>(m.bonds.i[b]) << 32) |
        static_cast<std::uint32_t>(m.bonds.j[b]));
  for (const auto& c : m.wall_contacts)
    mix((static_cast<std::uint64_t>(c.wall) << 32) | static_cast<std::uint32_t>(c.particle));
  mix(dofs.rotations());
  return h;
}
} // namespace

// The particles' block rows are numbered along a Hilbert curve and split into contiguous runs,
// one per rank: each rank's particles form a compact patch, so few bonds cross between ranks.
// Each rank computes and inserts only its own block rows, straight from the bond law, in chunks
// (computed in parallel, inserted in order), so no copy of the whole matrix is ever held.
bool PetscSolver::factor_model(const Model& m, const DofMap& dofs) {
  auto t0 = Clock::now();
  auto& I = *impl_;
  const long nodes = static_cast<long>(m.particles.size());
  const std::uint64_t key = model_key(m, dofs);
  int same = I.M && I.from_model && I.model_key == key;
  // Every rank must take the same branch (the structure is built collectively).
  petsc_check(MPI_Allreduce(MPI_IN_PLACE, &same, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD),
              "MPI_Allreduce");
  const bool reuse = same != 0;
  { // The rows' adjacency and buffers go before the preconditioner's set-up, where memory peaks.
    const BlockRowAssembler rows(m, dofs);
    if (!reuse) {
      I.release();
      I.n = dofs.size();
      I.bs = rows.block_size();
      I.number_blocks(m);
      const long t0r = I.row0 / I.bs, mine = static_cast<long>(I.mine.size());
      I.pad.assign(I.n, 0);
      I.extra.clear();
      I.source.clear();
      for (long p = 0; p < nodes; ++p) {
        int k = 0;
        for (int c = 0; c < I.bs; ++c) {
          const PetscInt row = static_cast<PetscInt>(I.bs * I.pos[p] + c);
          if (dofs.active(p, c)) {
            if (I.part) // where solve() finds the value: this rank's x, or after it the ghosts'
              I.source.push_back(static_cast<PetscInt>(
                  p < static_cast<long>(I.mine.size())
                      ? row - I.row0
                      : (I.row1 - I.row0) + I.bs * (p - static_cast<long>(I.mine.size())) + c));
            I.pad[dofs.first(p) + k++] = row;
          } else if (I.owns(row))
            I.extra.push_back(row);
        }
      }
      std::vector<PetscInt> full_d(mine, 1), full_o(mine, 0), upper_d(mine, 1), upper_o(mine, 0);
      for (long k = 0; k < mine; ++k) {
        const std::int32_t p = I.mine[k];
        const std::int32_t* q = rows.neighbours(p);
        for (int e = 0; e < rows.degree(p); ++e) {
          const long tq = I.pos[q[e]];
          const bool here = tq >= t0r && tq < t0r + mine;
          (here ? full_d : full_o)[k]++;
          if (tq > t0r + k) (here ? upper_d : upper_o)[k]++;
        }
      }
      I.create_matrix(I.bs * I.global_blocks, full_d, full_o, upper_d, upper_o);
      I.block_id.resize(mine);
      for (long k = 0; k < mine; ++k)
        I.block_id[k] = I.part ? static_cast<long>(m.part.global_id[I.mine[k]]) : I.mine[k];
      // Rigid-body modes about the centroid of all particles (the same on every rank).
      double c[3] = {0, 0, 0};
      for (std::int32_t p : I.mine)
        c[0] += m.particles.x[p], c[1] += m.particles.y[p], c[2] += 1;
      petsc_check(MPI_Allreduce(MPI_IN_PLACE, c, 3, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD),
                  "MPI_Allreduce");
      const double xc = c[2] > 0 ? c[0] / c[2] : 0, yc = c[2] > 0 ? c[1] / c[2] : 0;
      std::vector<std::vector<double>> local(3, std::vector<double>(I.row1 - I.row0, 0.0));
      for (long k = 0; k < mine; ++k) {
        const std::int32_t p = I.mine[k];
        const long at = I.bs * k;
        const double x = m.particles.x[p] - xc, y = m.particles.y[p] - yc;
        if (dofs.active(p, 0)) local[0][at] = 1, local[2][at] = -y;
        if (dofs.active(p, 1)) local[1][at + 1] = 1, local[2][at + 1] = x;
        if (I.bs == 3 && dofs.active(p, 2)) local[2][at + 2] = 1;
      }
      I.set_near_null_space(local);
      stats_.ordering = I.create_solver();
      I.from_model = true;
      I.model_key = key;
      ++stats_.analyses;
    } else {
      petsc_check(MatZeroEntries(I.M), "MatZeroEntries");
    }
    stats_.analyse_seconds = since(t0);

    t0 = Clock::now();
    const int bs = I.bs;
    const long mine = static_cast<long>(I.mine.size());
    constexpr long chunk = 32768;
    std::vector<long> off(chunk + 1);
    std::vector<double> buf;
    std::vector<PetscInt> cols;
    std::vector<std::pair<PetscInt, int>> blocks;
    std::vector<double> sorted;
    double diag_sum = 0, diag_count = 0;
    std::vector<long> unheld; // particles with an unknown that nothing holds
    for (long c0 = 0; c0 < mine; c0 += chunk) {
      const long c1 = std::min(mine, c0 + chunk);
      off[0] = 0;
      for (long t = c0; t < c1; ++t)
        off[t - c0 + 1] = off[t - c0] + bs * bs * (1 + rows.degree(I.mine[t]));
      buf.resize(off[c1 - c0]);
#pragma omp parallel for schedule(static)
      for (long t = c0; t < c1; ++t)
        rows.row(I.mine[t], buf.data() + off[t - c0]);
      for (long t = c0; t < c1; ++t) {
        const std::int32_t p = I.mine[t];
        const int deg = rows.degree(p), width = bs * (1 + deg);
        const double* v = buf.data() + off[t - c0];
        for (int c = 0; c < bs; ++c) {
          if (!dofs.active(p, c)) continue;
          const double d = v[c * width + c];
          diag_sum += std::abs(d), ++diag_count;
          // Nothing holds this unknown: a mechanism by itself.
          if (!(d > 0) && (unheld.empty() || unheld.back() != I.block_id[t]))
            unheld.push_back(I.block_id[t]);
        }
        // PETSc inserts a row fastest with its columns in increasing order.
        blocks.resize(1 + deg);
        const PetscInt row = I.row0 / bs + static_cast<PetscInt>(t);
        blocks[0] = {row, 0};
        for (int k = 0; k < deg; ++k)
          blocks[1 + k] = {I.pos[rows.neighbours(p)[k]], 1 + k};
        std::sort(blocks.begin(), blocks.end());
        cols.resize(1 + deg);
        sorted.resize(bs * width);
        for (int k = 0; k <= deg; ++k) {
          cols[k] = blocks[k].first;
          for (int r = 0; r < bs; ++r)
            std::copy_n(v + r * width + blocks[k].second * bs, bs, &sorted[r * width + k * bs]);
        }
        petsc_check(
            MatSetValuesBlocked(I.M, 1, &row, 1 + deg, cols.data(), sorted.data(), ADD_VALUES),
            "MatSetValuesBlocked");
      }
    }
    double sums[3] = {diag_sum, diag_count, static_cast<double>(unheld.size())};
    petsc_check(MPI_Allreduce(MPI_IN_PLACE, sums, 3, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD),
                "MPI_Allreduce");
    // Found while filling (every rank takes the branch): the probe's scaling needs a diagonal.
    if (sums[2] > 0) {
      std::vector<long> ids = gather_ids(unheld);
      throw SingularSystem(count_of(ids.size(), "particle") +
                               " with unknowns of no stiffness at all",
                           -1, std::move(ids));
    }
    I.padding_diagonal = sums[1] > 0 && sums[0] > 0 ? sums[0] / sums[1] : 1.0;
    stats_.assemble_seconds = since(t0);
  }
  t0 = Clock::now();
  I.set_up(0.0);
  stats_.factor_seconds = since(t0);
  note_multigrid();
  t0 = Clock::now();
  check_for_mechanism();
  stats_.probe_seconds = since(t0);
  return reuse;
}

std::vector<double> PetscSolver::solve(const std::vector<double>& rhs) {
  const auto t0 = Clock::now();
  auto& I = *impl_;
  if (!I.ksp) throw std::logic_error("PetscSolver::solve before analyse/factor");
  if (static_cast<long>(rhs.size()) != I.n)
    throw std::invalid_argument("PetscSolver::solve: right-hand side of the wrong size");
  PetscScalar* a = nullptr;
  petsc_check(VecSet(I.b, 0.0), "VecSet");
  petsc_check(VecGetArray(I.b, &a), "VecGetArray");
  for (long i = 0; i < I.n; ++i)
    if (I.owns(I.pad[i])) a[I.pad[i] - I.row0] = rhs[i];
  petsc_check(VecRestoreArray(I.b, &a), "VecRestoreArray");
  PetscReal rtol = 0, atol = 0, dtol = 0;
  PetscInt max_it = 0;
  petsc_check(KSPGetTolerances(I.ksp, &rtol, &atol, &dtol, &max_it), "KSPGetTolerances");
  KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
  PetscInt its = 0, all_its = 0;
  PetscReal rn = 0, bn = 0;
  petsc_check(VecNorm(I.b, NORM_2, &bn), "VecNorm");
  // The answer is taken only if it meets the tolerance asked for (-ksp_rtol, -ksp_atol) by its
  // true residual, whatever the KSP tested (another norm, none for preonly) and whyever it
  // stopped. A KSP that met the tolerance by its own recurrence but not truly (round-off lets
  // the two drift apart by a few percent) goes on from its answer, at most twice.
  PetscBool guess = PETSC_FALSE; // the user's -ksp_initial_guess_nonzero, for the first pass
  petsc_check(KSPGetInitialGuessNonzero(I.ksp, &guess), "KSPGetInitialGuessNonzero");
  for (int pass = 0; pass < 3; ++pass) {
    petsc_check(KSPSetInitialGuessNonzero(I.ksp, pass > 0 ? PETSC_TRUE : guess),
                "KSPSetInitialGuessNonzero");
    petsc_check(KSPSolve(I.ksp, I.b, I.x), "KSPSolve");
    petsc_check(KSPGetConvergedReason(I.ksp, &reason), "KSPGetConvergedReason");
    petsc_check(KSPGetIterationNumber(I.ksp, &its), "KSPGetIterationNumber");
    all_its += its;
    petsc_check(MatMult(I.M, I.x, I.r), "MatMult");
    petsc_check(VecAYPX(I.r, -1.0, I.b), "VecAYPX");
    petsc_check(VecNorm(I.r, NORM_2, &rn), "VecNorm");
    const bool claimed = reason == KSP_CONVERGED_RTOL || reason == KSP_CONVERGED_ATOL;
    if (!claimed || rn <= std::max(rtol * bn, atol)) break;
  }
  petsc_check(KSPSetInitialGuessNonzero(I.ksp, guess), "KSPSetInitialGuessNonzero");
  its = all_its;
  stats_.iterations = static_cast<int>(its);
  stats_.residual = bn > 0 ? rn / bn : rn;
  stats_.solve_seconds = since(t0);
  if (!I.options_checked) { // every option that applies has been read by now
    I.options_checked = true;
    refuse_unused_options();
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
  std::vector<double> out(I.n);
  if (I.part) { // the owned particles' values and the ghosts'
    petsc_check(VecScatterBegin(I.to_ghosts, I.x, I.x_ghost, INSERT_VALUES, SCATTER_FORWARD),
                "VecScatter");
    petsc_check(VecScatterEnd(I.to_ghosts, I.x, I.x_ghost, INSERT_VALUES, SCATTER_FORWARD),
                "VecScatter");
    const PetscScalar *xa = nullptr, *ga = nullptr;
    petsc_check(VecGetArrayRead(I.x, &xa), "VecGetArrayRead");
    petsc_check(VecGetArrayRead(I.x_ghost, &ga), "VecGetArrayRead");
    const PetscInt local = I.row1 - I.row0;
    for (long i = 0; i < I.n; ++i)
      out[i] = I.source[i] < local ? xa[I.source[i]] : ga[I.source[i] - local];
    petsc_check(VecRestoreArrayRead(I.x_ghost, &ga), "VecRestoreArrayRead");
    petsc_check(VecRestoreArrayRead(I.x, &xa), "VecRestoreArrayRead");
    return out;
  }
  // The whole solution on every rank, so that everything after the solve stays as it is.
  Vec all = I.x;
  if (I.to_all) {
    petsc_check(VecScatterBegin(I.to_all, I.x, I.x_all, INSERT_VALUES, SCATTER_FORWARD),
                "VecScatter");
    petsc_check(VecScatterEnd(I.to_all, I.x, I.x_all, INSERT_VALUES, SCATTER_FORWARD),
                "VecScatter");
    all = I.x_all;
  }
  const PetscScalar* xa = nullptr;
  petsc_check(VecGetArrayRead(all, &xa), "VecGetArrayRead");
  for (long i = 0; i < I.n; ++i)
    out[i] = xa[I.pad[i]];
  petsc_check(VecRestoreArrayRead(all, &xa), "VecRestoreArrayRead");
  return out;
}

} // namespace bdem
