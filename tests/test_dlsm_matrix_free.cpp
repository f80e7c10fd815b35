// The DLSM's static solve without assembling K (statics/matrix_free_solve): the operator
// (assembly/MatrixFreeStiffness, the explicit DLSM's passes plus the wall springs) against the
// assembled K, the pairwise stand-in (assembly/PairwiseBlockRows) against the DLSM's K where they
// must agree (ks = 0), and the solve against CHOLMOD's, on blocks between the UCS platens.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "assembly/MatrixFreeStiffness.hpp"
#include "assembly/PairwiseBlockRows.hpp"
#include "assembly/assemble_stiffness.hpp"
#include "interactions/dlsm.hpp"
#include "interactions/model_forces.hpp"
#include "parallel/petsc_runtime.hpp"
#include "solvers/CholmodSolver.hpp"
#include "solvers/PetscSolver.hpp"
#include "solvers/petsc_threaded_mult.hpp"
#include "statics/matrix_free_solve.hpp"
#include "tests/builders.hpp"

using namespace bdem;

namespace {
double norm(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x * x;
  return std::sqrt(s);
}
double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}
std::vector<double> random_vector(std::size_t n, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  std::vector<double> v(n);
  for (double& x : v)
    x = d(g);
  return v;
}
// y = A x for block rows over a DofMap's unknowns (the numbering BlockRowSource promises).
std::vector<double> rows_times(const BlockRowSource& A, const DofMap& dofs,
                               const std::vector<double>& x) {
  const int bs = A.block_size();
  std::vector<double> y(x.size(), 0.0), row;
  for (std::size_t p = 0; p < A.blocks(); ++p) {
    const int deg = A.degree(p), width = bs * (1 + deg);
    row.resize(static_cast<std::size_t>(bs * width));
    A.row(p, row.data());
    for (int r = 0; r < bs; ++r) {
      const long i = dofs.index(p, r);
      if (i < 0) continue;
      for (int k = 0; k <= deg; ++k) {
        const std::size_t q = k == 0 ? p : static_cast<std::size_t>(A.neighbours(p)[k - 1]);
        for (int c = 0; c < bs; ++c)
          if (const long j = dofs.index(q, c); j >= 0) y[i] += row[r * width + bs * k + c] * x[j];
      }
    }
  }
  return y;
}
} // namespace

// K x by the law's action equals the assembled K times x on a 4 x 6 x 5 block between the UCS
// platens (their springs on the y faces) with the platens' pins, both signs of ks.
TEST(DlsmMatrixFree, OperatorIsTheAssembledStiffness) {
  for (const double r : {0.3, 0.0, -0.2}) {
    Model m = test::cubic_dlsm_model(4, 6, 5, r);
    test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
    const DofMap dofs = test::pressed_cubic_dofs(m, 4, 6, 5);
    StiffnessAssembler a(m, dofs);
    a.assemble();
    const MatrixFreeStiffness K(m, dofs);
    ASSERT_EQ(K.size(), a.matrix().n);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const std::vector<double> x = random_vector(static_cast<std::size_t>(K.size()), seed);
      const std::vector<double> assembled = a.matrix().multiply(x);
      std::vector<double> y(x.size());
      K.apply(x.data(), y.data());
      EXPECT_LT(distance(y, assembled), 1e-12 * norm(assembled)) << "r " << r;
    }
  }
}

// With ks = 0 the DLSM is its normal springs, so the stand-in with kt = 0 is its K exactly; with
// kt > 0 it adds the pair shear springs kt (I - n n^T): a rigid rotation w x x of a free block
// stretches none of the normal springs and gives each bond the shear energy
// 1/2 kt l^2 |w x n|^2 (w x n is normal to n), which the DLSM's K does not hold.
TEST(DlsmMatrixFree, PairwiseStandInIsTheNormalSpringsAndAPairShearSpring) {
  Model m = test::cubic_dlsm_model(4, 5, 4, 0.0);
  test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
  const DofMap dofs = test::pressed_cubic_dofs(m, 4, 5, 4);
  StiffnessAssembler a(m, dofs);
  a.assemble();
  const PairwiseBlockRows rows(m, dofs, 0.0);
  const std::vector<double> x = random_vector(static_cast<std::size_t>(dofs.size()), 7);
  const std::vector<double> assembled = a.matrix().multiply(x);
  EXPECT_LT(distance(rows_times(rows, dofs, x), assembled), 1e-12 * norm(assembled));
  Model free = test::cubic_dlsm_model(3, 3, 3, 0.2);
  const DofMap all = model_unknowns(free);
  std::vector<double> turn(static_cast<std::size_t>(all.size()));
  for (std::size_t p = 0; p < free.particles.size(); ++p) // w = e_z: (-y, x, 0)
    turn[3 * p] = -free.particles.y[p], turn[3 * p + 1] = free.particles.x[p];
  const auto energy = [&](double kt) {
    const PairwiseBlockRows s(free, all, kt);
    const std::vector<double> y = rows_times(s, all, turn);
    double e = 0;
    for (std::size_t i = 0; i < y.size(); ++i)
      e += 0.5 * y[i] * turn[i];
    return e;
  };
  EXPECT_LT(std::abs(energy(0.0)), 1e-6 * energy(0.2e9));
  double expected = 0;
  for (std::size_t b = 0; b < free.bonds.size(); ++b) {
    const double l = free.bonds.length[b], nx = free.bonds.nx[b], ny = free.bonds.ny[b];
    expected += 0.5 * 0.2e9 * l * l * (nx * nx + ny * ny); // |e_z x n|^2
  }
  EXPECT_NEAR(energy(0.2e9), expected, 1e-9 * expected);
}

namespace {
struct Solved {
  StaticResult direct, iterative;
};
Solved both(int nx, int ny, int nz, double r,
            double shear_fraction = MatrixFreeOptions{}.shear_fraction) {
  Model m = test::cubic_dlsm_model(nx, ny, nz, r);
  test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
  const DofMap dofs = test::pressed_cubic_dofs(m, nx, ny, nz);
  CholmodSolver cholmod("amd");
  PetscSolver petsc;
  MatrixFreeOptions o;
  o.shear_fraction = shear_fraction;
  return {solve_static(m, dofs, cholmod), solve_static_matrix_free(m, dofs, petsc, o)};
}
} // namespace

// The matrix-free solve (PETSc CG, rtol 1e-10 on the true residual, bdempmg on the stand-in with
// the 6 rigid modes) gives CHOLMOD's answer on the assembled K, and its answer passes the check
// against the interactions' own action.
TEST(DlsmMatrixFree, SolveGivesTheCholmodAnswer) {
  // The default stand-in (normal springs) at three ks, and one with a pair shear spring.
  for (const auto& [r, fraction] : {std::pair{0.2, MatrixFreeOptions{}.shear_fraction},
                                    {0.0, MatrixFreeOptions{}.shear_fraction},
                                    {-0.2, MatrixFreeOptions{}.shear_fraction},
                                    {0.2, 1.0}}) {
    const Solved s = both(6, 8, 6, r, fraction);
    const double rel = distance(s.iterative.u, s.direct.u) / norm(s.direct.u);
    std::printf("ks/kn %+.1f, 6 x 8 x 6, stand-in shear %.1f ks: %d iterations, u relative L2 "
                "%.2e, residual %.2e, force residual %.2e\n",
                r, fraction, s.iterative.stats.iterations, rel, s.iterative.residual,
                s.iterative.force_residual);
    EXPECT_TRUE(s.iterative.matrix_free);
    EXPECT_LT(rel, 1e-8) << "r " << r;
    EXPECT_LT(s.iterative.residual, 1e-10);
    EXPECT_LT(s.iterative.force_residual, 1e-9);
    EXPECT_GT(s.iterative.stats.iterations, 0);
    EXPECT_NEAR(s.iterative.reactions[1].normal / s.direct.reactions[1].normal, 1, 1e-9);
  }
}

// What it cannot take it refuses, naming why: a 2D law, and the DLSM's pair reading.
TEST(DlsmMatrixFree, RefusesLawsWithoutALinearAction) {
  Model pair = test::cubic_dlsm_model(3, 4, 3, 0.2);
  pair.law.dlsm_shear = DlsmShear::Pair;
  test::add_ucs_walls(pair, pair.law.kn, -0.01, 1e-6);
  const DofMap dofs = test::pressed_cubic_dofs(pair, 3, 4, 3);
  PetscSolver petsc;
  try {
    solve_static_matrix_free(pair, dofs, petsc);
    ADD_FAILURE() << "the pair reading was taken";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("pair reading"), std::string::npos) << e.what();
  }
  Model disks = test::triangle_model(6, 0.0, 0.2, 0.0);
  test::add_ucs_walls(disks, 1e9, -0.01, 1e-6);
  const DofMap d2 = model_unknowns(disks);
  std::string why;
  EXPECT_FALSE(matrix_free_law(disks, &why));
  EXPECT_NE(why.find("bonded_disk"), std::string::npos) << why;
  EXPECT_THROW(solve_static_matrix_free(disks, d2, petsc), ModelError);
}

// A block past its stability limit (4 x 6 x 4 between the platens at ks/kn = -0.6; the assembled
// diagnosis puts its limit at -0.530, test_instability.cpp) is refused, never solved.
TEST(DlsmMatrixFree, RefusesABlockThatIsNotPositiveDefinite) {
  Model m = test::cubic_dlsm_model(4, 6, 4, -0.6);
  test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
  const DofMap dofs = test::pressed_cubic_dofs(m, 4, 6, 4);
  PetscSolver petsc;
  try {
    solve_static_matrix_free(m, dofs, petsc);
    ADD_FAILURE() << "an unstable block was solved";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
  }
}

// The stand-in's threaded multiply (solvers/petsc_threaded_mult, which the matrix-free solve puts
// on its preconditioner matrix) gives PETSc's own product, row by row, on a random sparse matrix
// large enough to be split over the threads; a matrix of another type keeps PETSc's.
TEST(DlsmMatrixFree, ThreadedMultiplyIsPetscs) {
  petsc_ensure_initialized();
  const PetscInt n = 20000, per_row = 40;
  Mat A = nullptr;
  ASSERT_EQ(MatCreateSeqAIJ(PETSC_COMM_SELF, n, n, per_row, nullptr, &A), 0);
  std::mt19937 g(7);
  std::uniform_int_distribution<PetscInt> col(0, n - 1);
  std::uniform_real_distribution<double> val(-1, 1);
  for (PetscInt r = 0; r < n; ++r)
    for (int k = 0; k < per_row; ++k) {
      const PetscInt c = col(g);
      const PetscScalar v = val(g);
      ASSERT_EQ(MatSetValue(A, r, c, v, ADD_VALUES), 0);
    }
  ASSERT_EQ(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY), 0);
  ASSERT_EQ(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY), 0);
  Vec x = nullptr, y0 = nullptr, y1 = nullptr;
  ASSERT_EQ(MatCreateVecs(A, &x, &y0), 0);
  ASSERT_EQ(VecDuplicate(y0, &y1), 0);
  const std::vector<double> xv = random_vector(static_cast<std::size_t>(n), 11);
  PetscScalar* xa = nullptr;
  ASSERT_EQ(VecGetArray(x, &xa), 0);
  std::copy(xv.begin(), xv.end(), xa);
  ASSERT_EQ(VecRestoreArray(x, &xa), 0);
  ASSERT_EQ(MatMult(A, x, y0), 0); // PETSc's kernel
  EXPECT_TRUE(use_threaded_mult(A));
  ASSERT_EQ(VecSet(y1, 7.0), 0); // overwritten, not added to
  ASSERT_EQ(MatMult(A, x, y1), 0);
  const PetscScalar *a0 = nullptr, *a1 = nullptr;
  ASSERT_EQ(VecGetArrayRead(y0, &a0), 0);
  ASSERT_EQ(VecGetArrayRead(y1, &a1), 0);
  double worst = 0, scale = 0;
  for (PetscInt i = 0; i < n; ++i)
    worst = std::max(worst, std::abs(a0[i] - a1[i])), scale = std::max(scale, std::abs(a0[i]));
  ASSERT_EQ(VecRestoreArrayRead(y1, &a1), 0);
  ASSERT_EQ(VecRestoreArrayRead(y0, &a0), 0);
  EXPECT_GT(scale, 1.0);
  EXPECT_LE(worst, 1e-14 * scale);
  Mat B = nullptr;
  ASSERT_EQ(MatConvert(A, MATSEQBAIJ, MAT_INITIAL_MATRIX, &B), 0);
  EXPECT_FALSE(use_threaded_mult(B));
  MatDestroy(&B), MatDestroy(&A), VecDestroy(&x), VecDestroy(&y0), VecDestroy(&y1);
}

// The smoothers on the stand-in with its threaded multiply and its values written in place (the
// defaults) and on the operator with PETSc's multiply and inserted values (-bdem_pc_use_amat 1
// -bdem_threaded_mult 0 -bdem_stand_in_csr 0, as before) both give CHOLMOD's answer; the options
// are read (an unread one is refused). The stand-in inserted or written in place is the same
// matrix: with the rest alike the solve is the same to the bit.
TEST(DlsmMatrixFree, SmoothingOnTheStandInOrOnTheOperatorGivesTheCholmodAnswer) {
  const char* before = "-bdem_pc_use_amat 1 -bdem_threaded_mult 0 -bdem_stand_in_csr 0";
  std::vector<std::vector<double>> u;
  for (const char* options : {"", before, "-bdem_stand_in_csr 0"}) {
    petsc_insert_options(options);
    const Solved s = both(6, 8, 6, 0.2);
    for (const char* name : {"-bdem_pc_use_amat", "-bdem_threaded_mult", "-bdem_stand_in_csr"})
      petsc_clear_option(name);
    const double rel = distance(s.iterative.u, s.direct.u) / norm(s.direct.u);
    std::printf("options \"%s\": %d iterations (mechanism check %d), u relative L2 %.2e\n", options,
                s.iterative.stats.iterations, s.iterative.stats.probe_iterations, rel);
    EXPECT_LT(rel, 1e-8) << options;
    EXPECT_LT(s.iterative.residual, 1e-10) << options;
    EXPECT_LT(s.iterative.force_residual, 1e-9) << options;
    u.push_back(s.iterative.u);
  }
  EXPECT_EQ(u[0], u[2]);
}

// The check's action summed on the threads (add_internal_forces over DlsmBonds, in four runs of
// bonds) is the bonds' serial sum to round-off, and the same bits on one thread and on two.
TEST(DlsmMatrixFree, ThreadedActionIsTheSerialSum) {
  Model m = test::cubic_dlsm_model(30, 32, 8, 0.2); // 41,000-odd bonds: above the threaded size
  const DlsmBonds bonds(m);
  ASSERT_GT(bonds.size(), 32768u);
  const std::vector<double> u = random_vector(3 * m.particles.size(), 5);
  std::vector<double> serial(u.size(), 0.0);
  for (std::size_t k = 0; k < bonds.size(); ++k)
    bonds.add_internal_force(k, u.data(), serial.data());
  const auto summed = [&](int threads) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    std::vector<double> r(u.size(), 0.0);
    add_internal_forces(bonds, u.data(), r.data(), r.size());
    omp_set_num_threads(before);
    return r;
  };
  const std::vector<double> one = summed(1), two = summed(2);
  EXPECT_EQ(one, two);
  EXPECT_LT(distance(two, serial), 1e-13 * norm(serial));
  EXPECT_GT(norm(serial), 0.0);
}
