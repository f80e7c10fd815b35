// The DLSM's static solve without assembling K (statics/matrix_free_solve): the operator
// (assembly/MatrixFreeStiffness, the explicit DLSM's passes plus the wall springs) against the
// assembled K, the pairwise stand-in (assembly/PairwiseBlockRows) against the DLSM's K where they
// must agree (ks = 0), and the solve against CHOLMOD's, on blocks between the UCS platens.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "assembly/MatrixFreeStiffness.hpp"
#include "assembly/PairwiseBlockRows.hpp"
#include "assembly/assemble_stiffness.hpp"
#include "solvers/CholmodSolver.hpp"
#include "solvers/PetscSolver.hpp"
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
