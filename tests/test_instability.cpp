// An unstable model (a stiffness matrix with a negative eigenvalue: the DLSM's free surface with a
// shear stiffness too negative, docs/dlsm.md) is refused by the static solve with where its
// unstable mode lives and the ks/kn at which that model loses definiteness, checked against a
// dense eigen-decomposition of the same matrices (Eigen, not CHOLMOD).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "assembly/assemble_stiffness.hpp"
#include "linalg/lowest_eigenpair.hpp"
#include "model/CubicPacking.hpp"
#include "solvers/CholmodSolver.hpp"
#include "statics/StaticSolve.hpp"
#include "statics/instability.hpp"
#include "tests/builders.hpp"
#include "tests/pressed_block.hpp"

using namespace bdem;

namespace {
using test::lowest_at;
using test::PressedBlock;
using test::refusal;

TEST(Instability, TheStaticSolveSaysWhereAndFromWhichKsItIsUnstable) {
  const PressedBlock b(-0.6);
  CholmodSolver solver("amd");
  const std::string what = refusal([&] { solve_static(b.m, b.dofs, solver); });
  EXPECT_NE(what.find("not positive definite"), std::string::npos) << what;
  EXPECT_NE(what.find("faces"), std::string::npos) << what;
  const auto at = what.find("stable for ks/kn above ");
  ASSERT_NE(at, std::string::npos) << what;
  const double limit = std::stod(what.substr(at + 23));
  EXPECT_GT(limit, -0.6);
  EXPECT_LT(limit, 0.0);
  // The dense spectrum changes sign there: definite just above, not just below.
  EXPECT_GT(lowest_at(limit + 2e-4), 0.0) << limit;
  EXPECT_LT(lowest_at(limit - 2e-4), 0.0) << limit;
}

// The mode the diagnosis reports is the dense lowest eigenvector's, and it sits on the surface.
TEST(Instability, TheUnstableModeIsTheLowestEigenvectorOnTheSurface) {
  const PressedBlock b(-0.6);
  const SymmetricMatrix K = b.K();
  CholmodSolver solver("amd");
  solver.analyse(K);
  const Mechanism m = diagnose_mechanism(K, solver);
  ASSERT_TRUE(m.indefinite);
  EXPECT_FALSE(m.found);
  EXPECT_LT(m.rayleigh, 0.0);
  const auto es = PressedBlock::eigen(K);
  ASSERT_LT(es.eigenvalues()[0], 0.0);
  // The diagnosis's mode is in the unit-diagonal scaling: compare directions after undoing it.
  const auto d = K.diagonal();
  Eigen::VectorXd mode(K.n);
  for (long k = 0; k < K.n; ++k)
    mode[k] = m.mode[k] / std::sqrt(d[k]);
  mode.normalize();
  const Eigen::VectorXd v = es.eigenvectors().col(0);
  // One clearly lowest mode (the next is less than half as negative, or positive): the same one.
  ASSERT_GT(es.eigenvalues()[1], 0.5 * es.eigenvalues()[0]);
  EXPECT_GT(std::abs(mode.dot(v)), 0.9);
  const ModePlaces w = mode_places(b.m, K, std::vector<double>(v.data(), v.data() + v.size()));
  EXPECT_NEAR(w.interior + w.faces + w.edges + w.corners, 1.0, 1e-12);
  EXPECT_GT(w.faces + w.edges + w.corners, 0.9);
}

// LOBPCG against an analytic spectrum: the 1D Laplacian tridiag(-1, 2, -1) shifted by -0.5 has
// eigenvalues 2 - 2 cos(k pi / (n + 1)) - 0.5, the lowest negative. With the unshifted
// Laplacian's inverse as preconditioner it takes a few iterations, with none (T = I) hundreds,
// to the same pair.
TEST(LowestEigenpair, FindsTheLowestOfAShiftedLaplacian) {
  const long n = 120;
  struct Laplacian final : LinearOperator {
    Laplacian(long size, double s) : n(size), shift(s) {}
    long n;
    double shift;
    long size() const override { return n; }
    void apply(const double* x, double* y) const override {
      for (long i = 0; i < n; ++i)
        y[i] = (2 + shift) * x[i] - (i > 0 ? x[i - 1] : 0) - (i + 1 < n ? x[i + 1] : 0);
    }
  };
  const Laplacian A(n, -0.5);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (long i = 0; i < n; ++i) {
    L(i, i) = 2;
    if (i > 0) L(i, i - 1) = L(i - 1, i) = -1;
  }
  const Eigen::LLT<Eigen::MatrixXd> inverse(L);
  const Preconditioner exact = [&](const std::vector<double>& r) {
    const Eigen::VectorXd z = inverse.solve(Eigen::Map<const Eigen::VectorXd>(r.data(), n));
    return std::vector<double>(z.data(), z.data() + n);
  };
  const Preconditioner none = [](const std::vector<double>& r) { return r; };
  std::vector<double> start(n);
  for (long i = 0; i < n; ++i)
    start[i] = std::sin(0.37 * static_cast<double>(i * i)) + 0.1; // any start with a share of it
  const double expected = 2 - 2 * std::cos(M_PI / static_cast<double>(n + 1)) - 0.5;
  const LowestEigenpair fast = lowest_eigenpair(A, exact, start, 1e-10, 0, 100);
  ASSERT_TRUE(fast.converged);
  EXPECT_NEAR(fast.value, expected, 1e-12);
  EXPECT_LT(fast.iterations, 30);
  const LowestEigenpair slow = lowest_eigenpair(A, none, start, 1e-10, 0, 5000);
  ASSERT_TRUE(slow.converged);
  EXPECT_NEAR(slow.value, expected, 1e-12);
  EXPECT_GT(slow.iterations, fast.iterations);
  // The eigenvector is sin(pi i / (n + 1)), up to sign.
  double dot = 0, norm = 0;
  for (long i = 0; i < n; ++i) {
    const double s = std::sin(M_PI * static_cast<double>(i + 1) / static_cast<double>(n + 1));
    dot += s * fast.vector[i], norm += s * s;
  }
  EXPECT_NEAR(std::abs(dot) / std::sqrt(norm), 1.0, 1e-10);
  EXPECT_THROW(lowest_eigenpair(A, none, std::vector<double>(n, 0.0), 1e-10, 0, 10),
               std::invalid_argument);
}

// A cluster of close lowest eigenvalues (the larger blocks' surface modes): one vector wanders
// inside it and converges at the rate of its tiny gaps; a block of vectors that holds the cluster
// converges at the rate of the gap above it. Diagonal operator, eigenvalues 1 + 1e-4 i for
// i < 6, then from 2 up: the lowest pair is (1, e_0).
TEST(Instability, BlockLobpcgSettlesAClusterOneVectorDoesNot) {
  const long n = 400;
  struct Diagonal final : LinearOperator {
    long n;
    explicit Diagonal(long size) : n(size) {}
    static double value(long i) { return i < 6 ? 1 + 1e-4 * i : 2 + static_cast<double>(i) / 100; }
    long size() const override { return n; }
    void apply(const double* x, double* y) const override {
      for (long i = 0; i < n; ++i)
        y[i] = value(i) * x[i];
    }
  };
  const Diagonal A(n);
  const Preconditioner none = [](const std::vector<double>& r) { return r; };
  std::vector<std::vector<double>> starts(8, std::vector<double>(n));
  for (std::size_t j = 0; j < starts.size(); ++j)
    for (long i = 0; i < n; ++i)
      starts[j][i] = std::sin(0.37 * static_cast<double>(i * i) * static_cast<double>(j + 1)) + 0.1;
  const LowestEigenpair one = lowest_eigenpair(A, none, starts[0], 1e-10, 0, 200);
  EXPECT_FALSE(one.converged) << one.iterations; // wanders in the cluster
  std::vector<std::vector<double>> block;
  const LowestEigenpair many = lowest_eigenpair_block(A, none, starts, 1e-10, 0, 200, &block);
  ASSERT_TRUE(many.converged);
  EXPECT_LT(many.iterations, 80);
  EXPECT_NEAR(many.value, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(many.vector[0]), 1.0, 1e-9);
  ASSERT_EQ(block.size(), 8u); // the block holds the cluster: its Ritz values are the six
  for (long j = 0; j < 6; ++j) {
    std::vector<double> Ax(n);
    A.apply(block[j].data(), Ax.data());
    double q = 0;
    for (long i = 0; i < n; ++i)
      q += block[j][i] * Ax[i];
    EXPECT_NEAR(q, Diagonal::value(j), 1e-9) << j;
  }
  EXPECT_THROW(lowest_eigenpair_block(A, none, {}, 1e-10, 0, 10), std::invalid_argument);
  EXPECT_THROW(lowest_eigenpair_block(A, none, {starts[0], starts[0]}, 1e-10, 0, 10),
               std::invalid_argument); // dependent starts
}

// A stable model is not touched by any of this: the same block at ks/kn = -0.3 solves.
TEST(Instability, AStableNegativeShearBlockSolves) {
  const PressedBlock b(-0.3);
  CholmodSolver solver("amd");
  const StaticResult r = solve_static(b.m, b.dofs, solver);
  EXPECT_LT(r.force_residual, 1e-9);
}

} // namespace
