// Global stiffness assembly: against the bond law applied directly, and the affine-field patch
// test.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <dlfcn.h>
#include <filesystem>
#include <random>
#include <string>

#include "assembly/assemble_stiffness.hpp"
#include "interactions/model_forces.hpp"
#include "model/TrianglePacking.hpp"
#include "solvers/CholmodSolver.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;
using bdem::test::triangle_model;

namespace {
// Interior particles: all six nearest neighbours (and, for long bonds, every shell) present.
bool interior(const Particles& p, std::size_t k, double margin) {
  const Bounds b = disk_bounds(p);
  return p.x[k] > b.xmin + margin && p.x[k] < b.xmax - margin && p.y[k] > b.ymin + margin &&
         p.y[k] < b.ymax - margin;
}
} // namespace

TEST(Assembly, MatrixVectorProductEqualsBondLawForces) {
  Model m = triangle_model(6, 1.01, 0.3, 0.5);
  test::add_bottom_wall(m, 2e9);
  const DofMap dofs = test::free_dofs(m);
  StiffnessAssembler a(m, dofs);
  a.assemble();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> u(3 * m.particles.size());
  for (auto& v : u)
    v = U(rng);
  const auto Ku = a.matrix().multiply(dofs.restrict_to_unknowns(u));
  const auto net = residual_forces(m, u); // = -K u (walls fixed at zero displacement)
  double scale = 0;
  for (double v : Ku)
    scale = std::max(scale, std::abs(v));
  for (std::size_t k = 0; k < u.size(); ++k)
    EXPECT_NEAR(Ku[k], -net[k], 1e-10 * scale) << k;
}

TEST(Assembly, PatternIsSortedLowerTriangle) {
  const Model m = triangle_model(7, 1.01, 0.2, 0.0);
  const DofMap dofs = test::pinned_dofs(m, true, {{3, 0}, {10, 2}});
  StiffnessAssembler a(m, dofs);
  const SymmetricMatrix& K = a.matrix();
  EXPECT_EQ(K.n, 3 * static_cast<long>(m.particles.size()) - 2);
  for (long c = 0; c < K.n; ++c) {
    ASSERT_LT(K.colptr[c], K.colptr[c + 1]);
    EXPECT_EQ(K.rowind[K.colptr[c]], c);
    for (long k = K.colptr[c] + 1; k < K.colptr[c + 1]; ++k)
      EXPECT_LT(K.rowind[k - 1], K.rowind[k]);
  }
}

// Parameter: dGap / d (nearest neighbours; three shells).
class AffineField : public testing::TestWithParam<double> {};

TEST_P(AffineField, LeavesNoForceOnInteriorParticles) {
  // Uniform strain plus a rigid rotation, with theta = the rotation: the triangle lattice is
  // centrosymmetric, so every interior particle is in equilibrium under it (Sec. 2.2's
  // hyper-elastic assumption holds exactly).
  const double gap = GetParam();
  const Model m = triangle_model(100, gap, 0.5, 0.8);
  const Particles& p = m.particles;
  const double exx = 1e-4, eyy = -3e-4, exy = 2e-4, w = 5e-4;
  std::vector<double> u(3 * p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    u[3 * k] = exx * p.x[k] + (exy - w) * p.y[k];
    u[3 * k + 1] = (exy + w) * p.x[k] + eyy * p.y[k];
    u[3 * k + 2] = w;
  }
  const DofMap dofs = test::free_dofs(m);
  StiffnessAssembler a(m, dofs);
  a.assemble();
  const auto Ku = a.matrix().multiply(dofs.restrict_to_unknowns(u));
  // Scale: the force one bond carries under this strain.
  const double bond_force = m.law.kn * 20 * 4e-4;
  double worst = 0;
  int checked = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (interior(p, k, 3 * 20.0)) {
      ++checked;
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(Ku[3 * k + c]));
    }
  EXPECT_GT(checked, 8000);
  EXPECT_LT(worst / bond_force, 1e-10) << "dGap/d = " << gap;
}

INSTANTIATE_TEST_SUITE_P(Assembly, AffineField, testing::Values(0.01, 1.01), [](const auto& i) {
  return test::param_name({{"gap_over_d", i.param}});
});

// Parameter: CHOLMOD's fill-reducing ordering.
class CholmodOrdering : public testing::TestWithParam<const char*> {};

TEST_P(CholmodOrdering, SolvesLikeADenseSolver) {
  const char* ord = GetParam();
  Model m = triangle_model(8, 0.01, 0.2, 0.5);
  test::add_ucs_walls(m, 1e9, -0.01, 1e-6);
  const DofMap dofs = test::pinned_dofs(m, true, {{3, 0}});
  StiffnessAssembler a(m, dofs);
  a.assemble();
  const SymmetricMatrix& K = a.matrix();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(K.n, K.n);
  for (long c = 0; c < K.n; ++c)
    for (long k = K.colptr[c]; k < K.colptr[c + 1]; ++k)
      D(K.rowind[k], c) = D(c, K.rowind[k]) = K.values[k];
  const auto f = a.wall_load();
  const Eigen::VectorXd ref = D.ldlt().solve(Eigen::Map<const Eigen::VectorXd>(f.data(), K.n));
  CholmodSolver s(ord);
  s.analyse(K);
  s.factor(K);
  const auto x = s.solve(f);
  const Eigen::VectorXd xe = Eigen::Map<const Eigen::VectorXd>(x.data(), K.n);
  EXPECT_LT((xe - ref).norm(), 1e-9 * ref.norm()) << ord;
  EXPECT_GT(s.stats().factor_nnz, 0) << ord;
  // Refactoring new values with the same pattern reuses the analysis and stays right.
  SymmetricMatrix K2 = K;
  for (auto& v : K2.values)
    v *= 2;
  s.factor(K2);
  const auto x2 = s.solve(f);
  for (long k = 0; k < K.n; ++k)
    EXPECT_NEAR(x2[k], 0.5 * x[k], 1e-9 * ref.norm());
}

INSTANTIATE_TEST_SUITE_P(CholmodSolver, CholmodOrdering,
                         testing::Values("geometric", "nested_dissection", "amd", "cholmod"),
                         [](const auto& i) { return std::string(i.param); });

TEST(CholmodSolver, RunsOnOpenBlasNotTheReferenceBlas) {
  // CHOLMOD's supernodes run in whatever libblas.so.3 resolves to; the reference BLAS is several
  // times slower.
  const Model m = triangle_model(30, 0.01, 0.2, 0.5);
  const DofMap dofs = test::free_dofs(m);
  StiffnessAssembler a(m, dofs);
  a.assemble();
  SymmetricMatrix K = a.matrix();
  for (long c = 0; c < K.n; ++c)
    K.values[K.colptr[c]] += 1e9; // make it definite without walls
  CholmodSolver s;
  s.factor(K);
  // The library that provides dgemm_ to this process (LAPACK may pull OpenBLAS in beside a
  // reference BLAS, so a mere mapping would prove nothing).
  Dl_info info{};
  void* dgemm = dlsym(RTLD_DEFAULT, "dgemm_");
  ASSERT_NE(dgemm, nullptr);
  ASSERT_NE(dladdr(dgemm, &info), 0);
  std::error_code ec; // libblas.so.3 is a symlink chain through the alternatives system
  const std::string lib =
      std::filesystem::canonical(info.dli_fname ? info.dli_fname : "", ec).string();
  const bool openblas = lib.find("openblas") != std::string::npos;
  EXPECT_TRUE(openblas) << "dgemm_ comes from " << lib << ", not OpenBLAS (see scripts/setup)";
}
