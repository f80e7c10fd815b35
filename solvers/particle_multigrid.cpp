#include "solvers/particle_multigrid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallel/petsc_check.hpp"
#include "solvers/block_galerkin.hpp"
#include "solvers/petsc_threaded_mult.hpp"

namespace bdem {
namespace {

// The largest eigenvalue of D^-1 A, from the Lanczos numbers of a few CG steps on a random
// right-hand side (what GAMG does for its own smoothing).
double largest_eigenvalue(Mat A, const std::string& prefix) {
  KSP k = nullptr;
  petsc_check(KSPCreate(PetscObjectComm(reinterpret_cast<PetscObject>(A)), &k), "KSPCreate");
  petsc_check(KSPSetOptionsPrefix(k, prefix.c_str()), "KSPSetOptionsPrefix");
  petsc_check(KSPSetType(k, KSPCG), "KSPSetType");
  petsc_check(KSPSetOperators(k, A, A), "KSPSetOperators");
  PC pc = nullptr;
  petsc_check(KSPGetPC(k, &pc), "KSPGetPC");
  petsc_check(PCSetType(pc, PCJACOBI), "PCSetType");
  petsc_check(KSPSetComputeSingularValues(k, PETSC_TRUE), "KSPSetComputeSingularValues");
  petsc_check(KSPSetNormType(k, KSP_NORM_NONE), "KSPSetNormType");
  petsc_check(KSPSetTolerances(k, 0.0, 0.0, PETSC_DEFAULT, 10), "KSPSetTolerances");
  petsc_check(KSPSetFromOptions(k), "KSPSetFromOptions");
  Vec b = nullptr, x = nullptr;
  petsc_check(MatCreateVecs(A, &x, &b), "MatCreateVecs");
  PetscRandom rnd = nullptr;
  petsc_check(PetscRandomCreate(PetscObjectComm(reinterpret_cast<PetscObject>(A)), &rnd),
              "PetscRandomCreate");
  petsc_check(PetscRandomSetSeed(rnd, 20181), "PetscRandomSetSeed");
  petsc_check(PetscRandomSeed(rnd), "PetscRandomSeed");
  petsc_check(VecSetRandom(b, rnd), "VecSetRandom");
  petsc_check(PetscRandomDestroy(&rnd), "PetscRandomDestroy");
  petsc_check(KSPSolve(k, b, x), "KSPSolve (eigenvalue estimate)");
  PetscReal emax = 0, emin = 0;
  petsc_check(KSPComputeExtremeSingularValues(k, &emax, &emin), "KSPComputeExtremeSingularValues");
  petsc_check(VecDestroy(&b), "VecDestroy");
  petsc_check(VecDestroy(&x), "VecDestroy");
  petsc_check(KSPDestroy(&k), "KSPDestroy");
  return emax;
}

// PETSc log events (-log_view) for the parts of the set-up that are ours.
struct Events {
  PetscLogEvent aggregate = 0, prolongator = 0, smooth = 0, coarse = 0;
  Events() {
    PetscClassId id = 0;
    PetscClassIdRegister("bdem particle MG", &id);
    PetscLogEventRegister("bdemAggregate", id, &aggregate);
    PetscLogEventRegister("bdemTentativeP", id, &prolongator);
    PetscLogEventRegister("bdemSmoothP", id, &smooth);
    PetscLogEventRegister("bdemCoarseA", id, &coarse);
  }
};
const Events& events() {
  static const Events e;
  return e;
}

// This rank's block graph: block k couples to block q (both this rank's) where any of k's rows
// has an entry in q's columns. Couplings to other ranks' blocks are left out: aggregates stay
// on their rank, as GAMG's do.
struct BlockGraph {
  std::vector<PetscInt> ptr, adj;
};
BlockGraph local_block_graph(Mat A, int bs, PetscInt blocks) {
  Mat Ad = A;
  PetscBool mpi = PETSC_FALSE;
  petsc_check(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(A), MATMPIAIJ, &mpi),
              "MatGetType");
  if (mpi) petsc_check(MatMPIAIJGetSeqAIJ(A, &Ad, nullptr, nullptr), "MatMPIAIJGetSeqAIJ");
  PetscInt n = 0;
  const PetscInt *ia = nullptr, *ja = nullptr;
  PetscBool done = PETSC_FALSE;
  petsc_check(MatGetRowIJ(Ad, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done), "MatGetRowIJ");
  if (!done || n != bs * blocks) throw std::runtime_error("particle multigrid: no row structure");
  BlockGraph g;
  g.ptr.assign(blocks + 1, 0);
  std::vector<PetscInt> mark(blocks, -1);
  for (int pass = 0; pass < 2; ++pass) {
    std::fill(mark.begin(), mark.end(), -1);
    for (PetscInt k = 0; k < blocks; ++k) {
      PetscInt at = pass ? g.ptr[k] : 0;
      mark[k] = k;
      for (PetscInt e = ia[bs * k]; e < ia[bs * (k + 1)]; ++e) {
        const PetscInt q = ja[e] / bs;
        if (mark[q] == k) continue;
        mark[q] = k;
        if (pass)
          g.adj[at++] = q;
        else
          ++g.ptr[k + 1];
      }
    }
    if (!pass) {
      for (PetscInt k = 0; k < blocks; ++k)
        g.ptr[k + 1] += g.ptr[k];
      g.adj.resize(g.ptr[blocks]);
    }
  }
  petsc_check(MatRestoreRowIJ(Ad, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done),
              "MatRestoreRowIJ");
  return g;
}

// Aggregates of the block graph: aggregate of every block, and how many. Roots (in row order,
// which is a space-filling-curve order for whole models) take their 2-ring when all of it is
// free; a block left joins the aggregate of a neighbour, or of a neighbour that joined one;
// what is still left makes an aggregate with its free neighbours.
std::vector<PetscInt> aggregate(const BlockGraph& g, PetscInt blocks, PetscInt& count) {
  std::vector<PetscInt> agg(blocks, -1), ring;
  std::vector<PetscInt> seen(blocks, -1);
  count = 0;
  for (PetscInt k = 0; k < blocks; ++k) {
    if (agg[k] >= 0) continue;
    ring.assign(1, k);
    seen[k] = k;
    bool free = true;
    for (std::size_t begin = 0, d = 0; d < 2 && free; ++d) {
      const std::size_t end = ring.size();
      for (std::size_t i = begin; i < end && free; ++i)
        for (PetscInt e = g.ptr[ring[i]]; e < g.ptr[ring[i] + 1]; ++e) {
          const PetscInt q = g.adj[e];
          if (seen[q] == k) continue;
          if (agg[q] >= 0) {
            free = false;
            break;
          }
          seen[q] = k;
          ring.push_back(q);
        }
      begin = end;
    }
    if (!free) continue;
    for (PetscInt q : ring)
      agg[q] = count;
    ++count;
  }
  std::vector<PetscInt> joined(agg);
  for (PetscInt k = 0; k < blocks; ++k)
    if (agg[k] < 0)
      for (PetscInt e = g.ptr[k]; e < g.ptr[k + 1]; ++e)
        if (agg[g.adj[e]] >= 0) {
          joined[k] = agg[g.adj[e]];
          break;
        }
  for (PetscInt k = 0; k < blocks; ++k) {
    if (joined[k] >= 0) continue;
    for (PetscInt e = g.ptr[k]; e < g.ptr[k + 1] && joined[k] < 0; ++e)
      joined[k] = joined[g.adj[e]]; // a neighbour that joined one in the pass before
    if (joined[k] >= 0) continue;
    joined[k] = count;
    for (PetscInt e = g.ptr[k]; e < g.ptr[k + 1]; ++e)
      if (joined[g.adj[e]] < 0) joined[g.adj[e]] = count;
    ++count;
  }
  return joined;
}

// The tentative prolongator: on every aggregate the near-null space's rows, orthonormalised by
// Gram-Schmidt (twice, for the accuracy of the rotation against the translations), B = Q R;
// P0 holds Q, the coarse near-null space R. A column that depends on the others (an aggregate
// of one particle without rotations, or one whose pinned unknowns hide a mode) stays empty.
struct Tentative {
  Mat P0 = nullptr;
  std::vector<double> coarse_modes; ///< mode m of coarse column c at [m * columns + c]
  std::vector<PetscScalar> values;  ///< row r's nm entries at [r * nm]: P0 itself, by rows
  PetscInt columns = 0, first_column = 0;
  long dropped = 0; ///< mode columns left out
};
Tentative tentative_prolongator(Mat A, int bs, const std::vector<const PetscScalar*>& mode,
                                const std::vector<PetscInt>& agg, PetscInt count, bool as_matrix) {
  const MPI_Comm comm = PetscObjectComm(reinterpret_cast<PetscObject>(A));
  const int nm = static_cast<int>(mode.size());
  const PetscInt blocks = static_cast<PetscInt>(agg.size());
  Tentative t;
  t.columns = nm * count;
  petsc_check(MPI_Exscan(&t.columns, &t.first_column, 1, MPIU_INT, MPI_SUM, comm), "MPI_Exscan");
  PetscMPIInt rank = 0;
  petsc_check(MPI_Comm_rank(comm, &rank), "MPI_Comm_rank");
  if (rank == 0) t.first_column = 0; // MPI_Exscan leaves rank 0's undefined
  std::vector<PetscInt> start(count + 1, 0), member(blocks);
  for (PetscInt k = 0; k < blocks; ++k)
    ++start[agg[k] + 1];
  for (PetscInt a = 0; a < count; ++a)
    start[a + 1] += start[a];
  {
    std::vector<PetscInt> fill(start.begin(), start.end() - 1);
    for (PetscInt k = 0; k < blocks; ++k)
      member[fill[agg[k]]++] = k;
  }
  // CSR of P0, rows in this rank's row order; every row has its aggregate's columns.
  const PetscInt rows = bs * blocks;
  std::vector<PetscInt> ia(rows + 1, 0), ja(static_cast<std::size_t>(rows) * nm);
  std::vector<PetscScalar> va(ja.size(), 0.0);
  t.coarse_modes.assign(static_cast<std::size_t>(nm) * t.columns, 0.0);
  std::vector<double> B, R(nm * nm);
  for (PetscInt a = 0; a < count; ++a) {
    const PetscInt n = bs * (start[a + 1] - start[a]);
    B.assign(static_cast<std::size_t>(n) * nm, 0.0); // column m at [m * n]
    for (PetscInt k = start[a]; k < start[a + 1]; ++k)
      for (int c = 0; c < bs; ++c)
        for (int m = 0; m < nm; ++m)
          B[m * n + bs * (k - start[a]) + c] = mode[m][bs * member[k] + c];
    std::fill(R.begin(), R.end(), 0.0);
    double scale = 0;
    for (int j = 0; j < nm; ++j) {
      double* v = &B[j * n];
      double before = 0;
      for (PetscInt i = 0; i < n; ++i)
        before += v[i] * v[i];
      scale = std::max(scale, std::sqrt(before));
      for (int pass = 0; pass < 2; ++pass)
        for (int l = 0; l < j; ++l) {
          const double* u = &B[l * n];
          double d = 0;
          for (PetscInt i = 0; i < n; ++i)
            d += u[i] * v[i];
          for (PetscInt i = 0; i < n; ++i)
            v[i] -= d * u[i];
          R[l * nm + j] += d;
        }
      double norm = 0;
      for (PetscInt i = 0; i < n; ++i)
        norm += v[i] * v[i];
      norm = std::sqrt(norm);
      if (norm <= 1e-10 * scale) { // dependent: an empty column
        std::fill(v, v + n, 0.0);
        ++t.dropped;
        continue;
      }
      for (PetscInt i = 0; i < n; ++i)
        v[i] /= norm;
      R[j * nm + j] = norm;
    }
    for (PetscInt k = start[a]; k < start[a + 1]; ++k)
      for (int c = 0; c < bs; ++c) {
        const PetscInt row = bs * member[k] + c;
        for (int j = 0; j < nm; ++j) {
          ja[static_cast<std::size_t>(row) * nm + j] = t.first_column + nm * a + j;
          va[static_cast<std::size_t>(row) * nm + j] = B[j * n + bs * (k - start[a]) + c];
        }
      }
    for (int j = 0; j < nm; ++j)
      for (int m = 0; m < nm; ++m)
        t.coarse_modes[static_cast<std::size_t>(m) * t.columns + nm * a + j] = R[j * nm + m];
  }
  if (!as_matrix) {
    t.values = std::move(va);
    return t;
  }
  for (PetscInt r = 0; r < rows; ++r)
    ia[r + 1] = ia[r] + nm;
  petsc_check(MatCreate(comm, &t.P0), "MatCreate");
  petsc_check(MatSetSizes(t.P0, rows, t.columns, PETSC_DETERMINE, PETSC_DETERMINE), "MatSetSizes");
  petsc_check(MatSetBlockSizes(t.P0, bs, nm), "MatSetBlockSizes");
  petsc_check(MatSetType(t.P0, MATAIJ), "MatSetType");
  petsc_check(MatSeqAIJSetPreallocationCSR(t.P0, ia.data(), ja.data(), va.data()),
              "MatSeqAIJSetPreallocationCSR");
  petsc_check(MatMPIAIJSetPreallocationCSR(t.P0, ia.data(), ja.data(), va.data()),
              "MatMPIAIJSetPreallocationCSR");
  return t;
}

} // namespace

MatNullSpace orthonormal_null_space(MPI_Comm comm, std::vector<Vec>& vecs) {
  std::vector<Vec> kept;
  for (Vec v : vecs) {
    for (Vec u : kept) {
      PetscScalar d = 0;
      petsc_check(VecDot(v, u, &d), "VecDot");
      petsc_check(VecAXPY(v, -d, u), "VecAXPY");
    }
    PetscReal s = 0;
    petsc_check(VecNormalize(v, &s), "VecNormalize");
    if (s < 1e-12) // e.g. no rotation to speak of in a one-particle model
      petsc_check(VecDestroy(&v), "VecDestroy");
    else
      kept.push_back(v);
  }
  MatNullSpace nsp = nullptr;
  petsc_check(
      MatNullSpaceCreate(comm, PETSC_FALSE, static_cast<PetscInt>(kept.size()), kept.data(), &nsp),
      "MatNullSpaceCreate");
  for (Vec& v : kept)
    petsc_check(VecDestroy(&v), "VecDestroy");
  vecs.clear();
  return nsp;
}

ParticleHierarchy particle_hierarchy(Mat A, const std::string& esteig_prefix) {
  const MPI_Comm comm = PetscObjectComm(reinterpret_cast<PetscObject>(A));
  const Events& ev = events();
  ParticleHierarchy h;
  ParticleMultigridInfo& info = h.info;
  PetscInt r0 = 0, r1 = 0, bs = 1;
  petsc_check(MatGetOwnershipRange(A, &r0, &r1), "MatGetOwnershipRange");
  petsc_check(MatGetBlockSize(A, &bs), "MatGetBlockSize");
  const PetscInt blocks = (r1 - r0) / bs;
  MatNullSpace nsp = nullptr;
  petsc_check(MatGetNearNullSpace(A, &nsp), "MatGetNearNullSpace");
  if (!nsp) throw std::logic_error("particle multigrid: no near-null space on the matrix");
  PetscBool has_const = PETSC_FALSE;
  PetscInt nm = 0;
  const Vec* modes = nullptr;
  petsc_check(MatNullSpaceGetVecs(nsp, &has_const, &nm, &modes), "MatNullSpaceGetVecs");

  PetscLogEventBegin(ev.aggregate, 0, 0, 0, 0);
  PetscInt count = 0;
  const std::vector<PetscInt> agg = aggregate(local_block_graph(A, bs, blocks), blocks, count);
  PetscLogEventEnd(ev.aggregate, 0, 0, 0, 0);

  // One process: the products on the threads from the aggregates (block_galerkin.hpp); under
  // MPI, PETSc's. -bdem_pmg_petsc_products 1 takes PETSc's on one process too.
  PetscMPIInt ranks = 1;
  petsc_check(MPI_Comm_size(comm, &ranks), "MPI_Comm_size");
  PetscBool seqaij = PETSC_FALSE, petsc_products = PETSC_FALSE;
  petsc_check(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(A), MATSEQAIJ, &seqaij),
              "MatGetType");
  petsc_check(
      PetscOptionsGetBool(nullptr, nullptr, "-bdem_pmg_petsc_products", &petsc_products, nullptr),
      "PetscOptionsGetBool");
  const bool threaded = ranks == 1 && seqaij && !petsc_products;

  PetscLogEventBegin(ev.prolongator, 0, 0, 0, 0);
  std::vector<const PetscScalar*> mode(nm);
  for (PetscInt m = 0; m < nm; ++m)
    petsc_check(VecGetArrayRead(modes[m], &mode[m]), "VecGetArrayRead");
  Tentative t = tentative_prolongator(A, bs, mode, agg, count, !threaded);
  for (PetscInt m = 0; m < nm; ++m)
    petsc_check(VecRestoreArrayRead(modes[m], &mode[m]), "VecRestoreArrayRead");
  PetscLogEventEnd(ev.prolongator, 0, 0, 0, 0);

  // One damped-Jacobi smoothing of the prolongator, P = (I - 4/(3 emax) D^-1 A) P0, and the
  // Galerkin coarse matrix P^T A P.
  PetscLogEventBegin(ev.smooth, 0, 0, 0, 0);
  info.emax = largest_eigenvalue(A, esteig_prefix);
  if (!(info.emax > 0) || !std::isfinite(info.emax)) // the same on every rank: a collective KSP
    throw std::runtime_error("particle multigrid: the largest eigenvalue of D^-1 A came out " +
                             std::to_string(info.emax) + " (a matrix with zero or NaN entries?)");
  const double omega = 4.0 / (3.0 * info.emax);
  Vec dinv = nullptr;
  petsc_check(MatCreateVecs(A, nullptr, &dinv), "MatCreateVecs");
  petsc_check(MatGetDiagonal(A, dinv), "MatGetDiagonal");
  petsc_check(VecReciprocal(dinv), "VecReciprocal");
  Mat P = nullptr, Ac = nullptr;
  if (threaded) {
    PetscLogEventEnd(ev.smooth, 0, 0, 0, 0); // P and P^T A P come out together
    PetscLogEventBegin(ev.coarse, 0, 0, 0, 0);
    const PetscScalar* d = nullptr;
    petsc_check(VecGetArrayRead(dinv, &d), "VecGetArrayRead");
    SmoothedGalerkin g = smoothed_galerkin(A, bs, nm, agg, count, t.values, d, omega);
    petsc_check(VecRestoreArrayRead(dinv, &d), "VecRestoreArrayRead");
    std::vector<PetscScalar>().swap(t.values);
    P = g.P;
    Ac = g.Ac;
    use_threaded_interpolation(P); // restriction and interpolation, every cycle
    petsc_check(VecDestroy(&dinv), "VecDestroy");
  } else {
    petsc_check(MatMatMult(A, t.P0, MAT_INITIAL_MATRIX, PETSC_DEFAULT, &P), "MatMatMult");
    // The products are made once: what PETSc keeps to redo them goes (as GAMG does), memory the
    // set-up would otherwise hold at its peak.
    petsc_check(MatProductClear(P), "MatProductClear");
    petsc_check(MatDiagonalScale(P, dinv, nullptr), "MatDiagonalScale");
    petsc_check(MatAYPX(P, -omega, t.P0, SUBSET_NONZERO_PATTERN), "MatAYPX");
    petsc_check(MatDestroy(&t.P0), "MatDestroy");
    petsc_check(VecDestroy(&dinv), "VecDestroy");
    PetscLogEventEnd(ev.smooth, 0, 0, 0, 0);
    PetscLogEventBegin(ev.coarse, 0, 0, 0, 0);
    petsc_check(MatPtAP(A, P, MAT_INITIAL_MATRIX, 2.0, &Ac), "MatPtAP");
    petsc_check(MatProductClear(Ac), "MatProductClear");
  }
  petsc_check(MatSetBlockSize(Ac, nm), "MatSetBlockSize");
  long counts[2] = {count, t.dropped}; // every rank takes the same branch below
  petsc_check(MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPI_LONG, MPI_SUM, comm), "MPI_Allreduce");
  info.aggregates = counts[0];
  info.dropped_columns = counts[1];
  if (info.dropped_columns > 0) { // an empty column left an empty coarse row: a 1 decouples it
    Vec d = nullptr;
    petsc_check(MatCreateVecs(Ac, nullptr, &d), "MatCreateVecs");
    petsc_check(MatGetDiagonal(Ac, d), "MatGetDiagonal");
    PetscScalar* a = nullptr;
    PetscInt n = 0;
    petsc_check(VecGetLocalSize(d, &n), "VecGetLocalSize");
    petsc_check(VecGetArray(d, &a), "VecGetArray");
    for (PetscInt i = 0; i < n; ++i)
      a[i] = a[i] == 0.0 ? 1.0 : 0.0;
    petsc_check(VecRestoreArray(d, &a), "VecRestoreArray");
    petsc_check(MatSetOption(Ac, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE), "MatSetOption");
    petsc_check(MatDiagonalSet(Ac, d, ADD_VALUES), "MatDiagonalSet");
    petsc_check(VecDestroy(&d), "VecDestroy");
  }
  std::vector<Vec> cvecs(nm);
  for (PetscInt m = 0; m < nm; ++m) {
    petsc_check(MatCreateVecs(Ac, nullptr, &cvecs[m]), "MatCreateVecs");
    PetscScalar* a = nullptr;
    petsc_check(VecGetArray(cvecs[m], &a), "VecGetArray");
    std::copy_n(&t.coarse_modes[static_cast<std::size_t>(m) * t.columns], t.columns, a);
    petsc_check(VecRestoreArray(cvecs[m], &a), "VecRestoreArray");
  }
  MatNullSpace cnsp = orthonormal_null_space(comm, cvecs);
  petsc_check(MatSetNearNullSpace(Ac, cnsp), "MatSetNearNullSpace");
  petsc_check(MatNullSpaceDestroy(&cnsp), "MatNullSpaceDestroy");
  PetscLogEventEnd(ev.coarse, 0, 0, 0, 0);

  PetscInt rows = 0;
  petsc_check(MatGetSize(Ac, &rows, nullptr), "MatGetSize");
  info.coarse_rows = rows;
  h.P = P;
  h.Ac = Ac;
  return h;
}

} // namespace bdem
