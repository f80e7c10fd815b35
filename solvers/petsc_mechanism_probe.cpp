#include "solvers/petsc_mechanism_probe.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "parallel/petsc_check.hpp"
#include "solvers/petsc_options.hpp"
#include "solvers/petsc_system.hpp"

namespace bdem {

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

namespace {
// A value in [-1, 1] for an unknown, from its block's name and component only: the probe starts
// from the same vector on any number of ranks and in any numbering.
double start_value(long id, int component) {
  std::uint64_t h = static_cast<std::uint64_t>(id) * 3 + static_cast<std::uint64_t>(component);
  h += 0x9e3779b97f4a7c15ull; // splitmix64
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
  h ^= h >> 31;
  return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;
}

// The mechanism check of factor_blocks' matrix, with the preconditioner already set
// up for it. Conjugate gradients on K y = 0 from a start y0 with a component along every
// unknown: every vector CG adds lies in M^-1 range(K) (M the preconditioner), which is
// M-orthogonal to the null space of K, so y keeps y0's null-space component and loses the rest
// as fast as a solve would. A nonsingular K leaves y ~ the reduction asked for; a mechanism
// leaves its share of y0, a null vector whose large entries are the blocks it moves. The
// solve itself cannot show this: with a load that does no work on the mechanism (consistent),
// CG converges to one of the equilibria and its Lanczos estimates never see the zero
// eigenvalue (the Krylov space is M-orthogonal to it).
class Probe {
public:
  // The start's share of a mechanism that moves m of n unknowns is about sqrt(m / n), and a
  // nonsingular K leaves about the reduction asked for (a few times it at most): the check
  // reduces ||M^-1 K y|| by 0.01 / sqrt(n) and looks closer above 0.1 / sqrt(n), which a
  // mechanism of one unknown's share still passes, ten times above what is left otherwise.
  static constexpr double check_share = 0.01, flag_share = 0.1;
  static constexpr double confirm_rtol = 1e-13;
  static constexpr double null_rayleigh = 1e-11; ///< as diagnose_mechanism's
  PetscSolver::System& S;
  Vec y = nullptr, sd = nullptr, w = nullptr; ///< y; sqrt(diag K) (1 on padding); work
  KSP kp = nullptr;
  int iterations = 0;

  explicit Probe(PetscSolver::System& system) : S(system) {
    petsc_check(VecDuplicate(S.x, &y), "VecDuplicate");
    petsc_check(VecDuplicate(S.x, &sd), "VecDuplicate");
    petsc_check(VecDuplicate(S.x, &w), "VecDuplicate");
    petsc_check(MatGetDiagonal(S.M, sd), "MatGetDiagonal");
    PetscScalar *d = nullptr, *a = nullptr;
    petsc_check(VecGetArray(sd, &d), "VecGetArray");
    petsc_check(VecGetArray(y, &a), "VecGetArray");
    const PetscInt local = S.row1 - S.row0;
    std::vector<char> padding(local, 0);
    for (PetscInt e : S.extra)
      padding[e - S.row0] = 1;
    for (PetscInt i = 0; i < local; ++i) {
      d[i] = padding[i] || !(d[i] > 0) ? 1.0 : std::sqrt(d[i]);
      const long id = S.block_id[i / S.bs];
      a[i] = padding[i] ? 0.0 : start_value(id, static_cast<int>(i % S.bs)) / d[i];
    }
    petsc_check(VecRestoreArray(y, &a), "VecRestoreArray");
    petsc_check(VecRestoreArray(sd, &d), "VecRestoreArray");
    // Its own KSP on the solve's preconditioner (shared, not set up again), under a prefix of
    // its own (bdem_probe_) so that the solve's options (and monitors) are not applied to it.
    petsc_check(KSPCreate(PETSC_COMM_WORLD, &kp), "KSPCreate");
    petsc_check(KSPSetOptionsPrefix(kp, kSolverPrefix), "KSPSetOptionsPrefix");
    petsc_check(KSPAppendOptionsPrefix(kp, "probe_"), "KSPAppendOptionsPrefix");
    petsc_check(KSPSetType(kp, KSPCG), "KSPSetType");
    PC pc = nullptr;
    petsc_check(KSPGetPC(S.ksp, &pc), "KSPGetPC");
    petsc_check(KSPSetPC(kp, pc), "KSPSetPC");
    petsc_check(KSPSetNormType(kp, KSP_NORM_PRECONDITIONED), "KSPSetNormType");
    petsc_check(KSPSetInitialGuessNonzero(kp, PETSC_TRUE), "KSPSetInitialGuessNonzero");
    petsc_check(KSPConvergedDefaultSetUIRNorm(kp), "KSPConvergedDefaultSetUIRNorm");
    petsc_check(VecSet(S.b, 0.0), "VecSet");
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
    petsc_check(KSPSolve(kp, S.b, y), "KSPSolve");
    PetscInt its = 0;
    petsc_check(KSPGetIterationNumber(kp, &its), "KSPGetIterationNumber");
    iterations += static_cast<int>(its);
    return before > 0 ? d_norm(y) / before : 0.0;
  }
  /// The blocks y moves, if y is a null vector of the scaled matrix (Rayleigh quotient
  /// y^T K y / y^T D y below null_rayleigh); none otherwise.
  std::vector<long> moved() {
    PetscReal yky = 0, ydy = 0;
    petsc_check(MatMult(S.op_mat(), y, w), "MatMult");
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
    const PetscInt local = S.row1 - S.row0;
    for (PetscInt i = 0; i < local; i += S.bs) {
      double amp = 0;
      for (int c = 0; c < S.bs; ++c)
        amp = std::max(amp, std::abs(a[i + c]));
      if (amp > 1e-3 * most) mine.push_back(S.block_id[i / S.bs]);
    }
    petsc_check(VecRestoreArrayRead(w, &a), "VecRestoreArrayRead");
    return gather_ids(mine);
  }
};

} // namespace

void PetscSolver::check_for_mechanism() {
  System& S = *sys_;
  stats_.probe_iterations = 0;
  // -bdem_mechanism_check 0: the user's call; the answer is then not checked for uniqueness.
  if (!solver_switch("mechanism_check", true)) return;
  Probe p(S);
  // As many iterations as a solve at most, twice over: a preconditioner that needs more (a
  // weak one given by the user) only sends the check to the closer look.
  PetscInt n = 0;
  petsc_check(MatGetSize(S.M, &n, nullptr), "MatGetSize");
  const double root = std::sqrt(static_cast<double>(std::max<PetscInt>(n, 1)));
  const double left = p.run(std::min(1e-3, Probe::check_share / root), 200);
  stats_.probe_iterations = p.iterations;
  if (!(left > Probe::flag_share / root)) return;
  p.run(Probe::confirm_rtol, 2000);
  stats_.probe_iterations = p.iterations;
  const std::vector<long> ids = p.moved();
  if (ids.empty()) return; // a slow preconditioner, not a mechanism
  throw SingularSystem("the matrix has a null space: " + count_of(ids.size(), "block") +
                           " move without deforming anything",
                       -1, ids);
}

} // namespace bdem
