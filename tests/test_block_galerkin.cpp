// The particle multigrid's threaded products (solvers/block_galerkin.hpp) against PETSc's own
// MatMatMult and MatPtAP on the same matrix, aggregates and tentative prolongator: a matrix of
// blocks on a 3D grid's 26-neighbour graph with irregular values (and, on some rows, entries of
// only part of a block), aggregates of 2 x 2 x 2 cells, random tentative blocks. Then the bits:
// the same on one and on two threads.
#include <gtest/gtest.h>

#include <omp.h>
#include <petscmat.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "parallel/petsc_runtime.hpp"
#include "solvers/block_galerkin.hpp"
#include "solvers/petsc_threaded_mult.hpp"

using namespace bdem;

namespace {

constexpr int kBs = 3, kNm = 6;
constexpr PetscInt kN = 6; // blocks per side

struct Problem {
  Mat A = nullptr;
  std::vector<PetscInt> agg;
  PetscInt count = 0;
  std::vector<PetscScalar> q, dinv;
  Problem() {
    petsc_ensure_initialized();
    const PetscInt blocks = kN * kN * kN, rows = kBs * blocks;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    MatCreateSeqAIJ(PETSC_COMM_SELF, rows, rows, 27 * kBs, nullptr, &A);
    MatSetBlockSize(A, kBs);
    const auto id = [](PetscInt x, PetscInt y, PetscInt z) { return (z * kN + y) * kN + x; };
    for (PetscInt z = 0; z < kN; ++z)
      for (PetscInt y = 0; y < kN; ++y)
        for (PetscInt x = 0; x < kN; ++x) {
          const PetscInt k = id(x, y, z);
          for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) {
                const PetscInt X = x + dx, Y = y + dy, Z = z + dz;
                if (X < 0 || Y < 0 || Z < 0 || X >= kN || Y >= kN || Z >= kN) continue;
                const PetscInt j = id(X, Y, Z);
                for (int c = 0; c < kBs; ++c)
                  for (int d = 0; d < kBs; ++d) {
                    if (j != k && (k + c + d) % 7 == 0) continue; // a partial block
                    const double v = j == k && c == d ? 30.0 + u(rng) : u(rng);
                    MatSetValue(A, kBs * k + c, kBs * j + d, v, INSERT_VALUES);
                  }
              }
          agg.push_back(id(x / 2, y / 2, z / 2) % (kN * kN * kN));
        }
    MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY);
    MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY);
    // Aggregate numbers 0 .. count-1 in the order they first appear.
    std::vector<PetscInt> number(blocks, -1);
    for (PetscInt& a : agg) {
      if (number[a] < 0) number[a] = count++;
      a = number[a];
    }
    q.resize(static_cast<std::size_t>(rows) * kNm);
    for (double& v : q)
      v = u(rng);
    dinv.resize(rows);
    for (double& v : dinv)
      v = 1.0 / (30.0 + u(rng));
  }
  ~Problem() { MatDestroy(&A); }

  // PETSc's products, as the multigrid made them before: P = -omega D^-1 (A P0) + P0, P^T A P.
  SmoothedGalerkin petsc(double omega) const {
    const PetscInt rows = static_cast<PetscInt>(dinv.size());
    Mat P0 = nullptr;
    MatCreateSeqAIJ(PETSC_COMM_SELF, rows, kNm * count, kNm, nullptr, &P0);
    for (PetscInt r = 0; r < rows; ++r)
      for (int m = 0; m < kNm; ++m)
        MatSetValue(P0, r, kNm * agg[r / kBs] + m, q[r * kNm + m], INSERT_VALUES);
    MatAssemblyBegin(P0, MAT_FINAL_ASSEMBLY);
    MatAssemblyEnd(P0, MAT_FINAL_ASSEMBLY);
    Vec d = nullptr;
    MatCreateVecs(A, nullptr, &d);
    PetscScalar* a = nullptr;
    VecGetArray(d, &a);
    for (PetscInt r = 0; r < rows; ++r)
      a[r] = dinv[r];
    VecRestoreArray(d, &a);
    SmoothedGalerkin g;
    MatMatMult(A, P0, MAT_INITIAL_MATRIX, PETSC_DEFAULT, &g.P);
    MatDiagonalScale(g.P, d, nullptr);
    MatAYPX(g.P, -omega, P0, SUBSET_NONZERO_PATTERN);
    MatPtAP(A, g.P, MAT_INITIAL_MATRIX, 2.0, &g.Ac);
    MatDestroy(&P0);
    VecDestroy(&d);
    return g;
  }
};

// max |X - Y| over max |Y|, entry by entry through dense copies (the matrices are small).
double relative_difference(Mat X, Mat Y) {
  Mat Xd = nullptr, Yd = nullptr;
  MatConvert(X, MATSEQDENSE, MAT_INITIAL_MATRIX, &Xd);
  MatConvert(Y, MATSEQDENSE, MAT_INITIAL_MATRIX, &Yd);
  PetscInt m = 0, n = 0, m2 = 0, n2 = 0;
  MatGetSize(Xd, &m, &n);
  MatGetSize(Yd, &m2, &n2);
  EXPECT_EQ(m, m2);
  EXPECT_EQ(n, n2);
  const PetscScalar *x = nullptr, *y = nullptr;
  MatDenseGetArrayRead(Xd, &x);
  MatDenseGetArrayRead(Yd, &y);
  double diff = 0, big = 0;
  for (PetscInt i = 0; i < m * n; ++i) {
    diff = std::max(diff, std::abs(x[i] - y[i]));
    big = std::max(big, std::abs(y[i]));
  }
  MatDenseRestoreArrayRead(Xd, &x);
  MatDenseRestoreArrayRead(Yd, &y);
  MatDestroy(&Xd);
  MatDestroy(&Yd);
  return big > 0 ? diff / big : diff;
}

std::vector<PetscScalar> values(Mat M) {
  const PetscScalar* a = nullptr;
  PetscInt n = 0;
  const PetscInt *ia = nullptr, *ja = nullptr;
  PetscBool done = PETSC_FALSE;
  MatGetRowIJ(M, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done);
  MatSeqAIJGetArrayRead(M, &a);
  std::vector<PetscScalar> v(a, a + ia[n]);
  MatSeqAIJRestoreArrayRead(M, &a);
  MatRestoreRowIJ(M, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done);
  return v;
}

} // namespace

TEST(BlockGalerkin, EqualsPetscsProducts) {
  const Problem p;
  ASSERT_EQ(p.count, 27); // 3 x 3 x 3 aggregates of 2 x 2 x 2 blocks
  const double omega = 0.02;
  SmoothedGalerkin ours =
      smoothed_galerkin(p.A, kBs, kNm, p.agg, p.count, p.q, p.dinv.data(), omega);
  SmoothedGalerkin ref = p.petsc(omega);
  EXPECT_LT(relative_difference(ours.P, ref.P), 1e-14);
  EXPECT_LT(relative_difference(ours.Ac, ref.Ac), 1e-13);
  // The smoothing must have done something: P differs from P0 off the own aggregate.
  PetscInt nnz_ours = 0, nnz_ref = 0;
  MatInfo info;
  MatGetInfo(ours.P, MAT_LOCAL, &info);
  nnz_ours = static_cast<PetscInt>(info.nz_used);
  MatGetInfo(ref.P, MAT_LOCAL, &info);
  nnz_ref = static_cast<PetscInt>(info.nz_used);
  EXPECT_EQ(nnz_ours, nnz_ref);
  EXPECT_GT(nnz_ours, static_cast<PetscInt>(p.q.size()));
  for (SmoothedGalerkin* g : {&ours, &ref}) {
    MatDestroy(&g->P);
    MatDestroy(&g->Ac);
  }
}

TEST(BlockGalerkin, SameBitsOnAnyThreadCount) {
  const Problem p;
  const int before = omp_get_max_threads();
  std::vector<PetscScalar> P[2], Ac[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    SmoothedGalerkin g = smoothed_galerkin(p.A, kBs, kNm, p.agg, p.count, p.q, p.dinv.data(), 0.02);
    P[threads - 1] = values(g.P);
    Ac[threads - 1] = values(g.Ac);
    MatDestroy(&g.P);
    MatDestroy(&g.Ac);
  }
  omp_set_num_threads(before);
  EXPECT_EQ(P[0], P[1]);
  EXPECT_EQ(Ac[0], Ac[1]);
}

// The prolongator's threaded interpolation and restriction (use_threaded_interpolation) against
// PETSc's own kernels on a random 9000 x 300 matrix (threaded above 4096 rows), y += P x with a
// separate and with the same vector, P^T x and z + P^T x; the transpose to the same bits on one
// and on two threads (fixed chunks).
TEST(BlockGalerkin, ThreadedInterpolationAndRestrictionArePetscs) {
  petsc_ensure_initialized();
  const PetscInt rows = 9000, cols = 300;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<PetscInt> col(0, cols - 1);
  Mat P = nullptr;
  MatCreateSeqAIJ(PETSC_COMM_SELF, rows, cols, 12, nullptr, &P);
  for (PetscInt r = 0; r < rows; ++r)
    for (int e = 0; e < 12; ++e)
      MatSetValue(P, r, col(rng), u(rng), ADD_VALUES);
  MatAssemblyBegin(P, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(P, MAT_FINAL_ASSEMBLY);
  const auto vec = [&](PetscInt n) {
    Vec v = nullptr;
    VecCreateSeq(PETSC_COMM_SELF, n, &v);
    PetscScalar* a = nullptr;
    VecGetArray(v, &a);
    for (PetscInt i = 0; i < n; ++i)
      a[i] = u(rng);
    VecRestoreArray(v, &a);
    return v;
  };
  Vec xc = vec(cols), xf = vec(rows), zf = vec(rows), zc = vec(cols);
  // What each operation gives with PETSc's kernels, then with ours.
  const auto run = [&](std::vector<Vec>& out) {
    Vec a = nullptr, b = nullptr, c = nullptr, d = nullptr, e = nullptr;
    VecDuplicate(zf, &a), VecDuplicate(zf, &b), VecDuplicate(zc, &c), VecDuplicate(zc, &d);
    VecDuplicate(zc, &e);
    MatMultAdd(P, xc, zf, a); // a = zf + P xc
    VecCopy(zf, b);
    MatMultAdd(P, xc, b, b); // in place
    VecSet(c, 5.0);
    MatMultTranspose(P, xf, c); // overwritten
    MatMultTransposeAdd(P, xf, zc, d);
    VecCopy(zc, e);
    MatMultTransposeAdd(P, xf, e, e);
    out = {a, b, c, d, e};
  };
  std::vector<Vec> ref, ours, ours1;
  run(ref);
  ASSERT_TRUE(use_threaded_interpolation(P));
  run(ours);
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  run(ours1);
  omp_set_num_threads(before);
  for (std::size_t k = 0; k < ref.size(); ++k) {
    PetscInt n = 0;
    VecGetLocalSize(ref[k], &n);
    const PetscScalar *r = nullptr, *o = nullptr, *o1 = nullptr;
    VecGetArrayRead(ref[k], &r), VecGetArrayRead(ours[k], &o), VecGetArrayRead(ours1[k], &o1);
    double worst = 0, scale = 0;
    bool same_bits = true;
    for (PetscInt i = 0; i < n; ++i) {
      worst = std::max(worst, std::abs(r[i] - o[i])), scale = std::max(scale, std::abs(r[i]));
      same_bits = same_bits && o[i] == o1[i];
    }
    EXPECT_GT(scale, 1.0) << k;
    EXPECT_LE(worst, 1e-13 * scale) << k;
    EXPECT_TRUE(same_bits) << k;
    VecRestoreArrayRead(ref[k], &r), VecRestoreArrayRead(ours[k], &o);
    VecRestoreArrayRead(ours1[k], &o1);
  }
  for (auto* set : {&ref, &ours, &ours1})
    for (Vec& v : *set)
      VecDestroy(&v);
  VecDestroy(&xc), VecDestroy(&xf), VecDestroy(&zf), VecDestroy(&zc);
  Mat B = nullptr;
  MatConvert(P, MATSEQBAIJ, MAT_INITIAL_MATRIX, &B);
  EXPECT_FALSE(use_threaded_interpolation(B)); // not AIJ: left to PETSc
  MatDestroy(&B), MatDestroy(&P);
}
