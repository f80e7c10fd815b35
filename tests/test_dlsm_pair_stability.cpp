// The pair reading's static solve refuses an unstable block (statics/nonsymmetric_stability):
// its K is not symmetric, so no Cholesky factor tells definiteness; the test is the symmetric
// part's definiteness (sufficient) and else K's eigenvalues nearest zero. Checked against the
// dense spectrum of the same K (Eigen's EigenSolver), which knows nothing of either test.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <string>

#include "assembly/assemble_general.hpp"
#include "solvers/UmfpackSolver.hpp"
#include "statics/nonsymmetric_solve.hpp"
#include "statics/nonsymmetric_stability.hpp"
#include "tests/builders.hpp"
#include "tests/dlsm_fixtures.hpp"

using namespace bdem;
using test::dense;

namespace {
constexpr int kNx = 4, kNy = 6, kNz = 4;

// The 4 x 6 x 4 block between the UCS platens, pair reading, ks = r kn.
Model pressed(double r) {
  Model m = test::cubic_dlsm_model(kNx, kNy, kNz, r);
  m.law.dlsm_shear = DlsmShear::Pair;
  test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
  return m;
}

struct Spectra {
  double lowest_real;      // of K's eigenvalues
  double lowest_symmetric; // of (K + K^T) / 2's
};
Spectra spectra(double r) {
  const Model m = pressed(r);
  const Eigen::MatrixXd K = dense(assemble_general(m, test::pressed_cubic_dofs(m, kNx, kNy, kNz)));
  const Eigen::MatrixXd S = 0.5 * (K + K.transpose());
  return {Eigen::EigenSolver<Eigen::MatrixXd>(K, false).eigenvalues().real().minCoeff(),
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues().minCoeff()};
}
} // namespace

// Stable blocks solve, and what the summary says of the test agrees with the dense spectra: the
// symmetric part definite where its lowest eigenvalue is positive, else K's lowest real part.
TEST(DlsmPairStability, AStableBlockSolvesAndSaysHowItsStabilityWasShown) {
  for (const double r : {0.3, 0.0, -0.2, -0.4, -0.5, -0.53}) {
    const Model m = pressed(r);
    UmfpackSolver lu;
    const StaticResult s =
        solve_static_nonsymmetric(m, test::pressed_cubic_dofs(m, kNx, kNy, kNz), lu);
    const Spectra d = spectra(r);
    std::printf("r %+.2f: %s (dense: K's lowest real part %.4g, the symmetric part's %.4g)\n", r,
                s.stability.c_str(), d.lowest_real, d.lowest_symmetric);
    ASSERT_GT(d.lowest_real, 0) << "r " << r;
    EXPECT_EQ(s.stability.find("positive definite") != std::string::npos, d.lowest_symmetric > 0)
        << s.stability;
    EXPECT_EQ(s.stability.rfind("stable", 0), 0u) << s.stability;
  }
}

// Below its limit the block is refused, saying where its mode lives and the limit, which the dense
// spectrum confirms: stable 0.003 above it, unstable 0.003 below (the bisection's step is 1e-3).
TEST(DlsmPairStability, AnUnstableBlockIsRefusedWithItsLimit) {
  const Model m = pressed(-0.6);
  UmfpackSolver lu;
  std::string what;
  try {
    solve_static_nonsymmetric(m, test::pressed_cubic_dofs(m, kNx, kNy, kNz), lu);
    ADD_FAILURE() << "an unstable block solved";
  } catch (const ModelError& e) {
    what = e.what();
  }
  std::printf("%s\n", what.c_str());
  EXPECT_NE(what.find("negative real part"), std::string::npos) << what;
  EXPECT_NE(what.find("faces"), std::string::npos) << what;
  const auto at = what.find("stable for ks/kn above ");
  ASSERT_NE(at, std::string::npos) << what;
  const double limit = std::stod(what.substr(at + 23));
  EXPECT_GT(spectra(limit + 0.003).lowest_real, 0) << limit;
  EXPECT_LT(spectra(limit - 0.003).lowest_real, 0) << limit;
  EXPECT_GT(limit, -0.6);
  EXPECT_LT(limit, -0.4);
  // The eigenvalue it found is the dense spectrum's lowest real part.
  const DofMap dofs = test::pressed_cubic_dofs(m, kNx, kNy, kNz);
  const SparseMatrix K = assemble_general(m, dofs);
  lu.factor(K);
  const NonsymmetricStability s = nonsymmetric_stability(K, dofs, lu);
  EXPECT_TRUE(s.unstable());
  EXPECT_NEAR(s.lowest_real / spectra(-0.6).lowest_real, 1, 1e-8);
}

// Without the pins the platens leave three rigid motions free: a mechanism, located (its
// particles named), not UMFPACK's bare "singular".
TEST(DlsmPairStability, ASingularBlockNamesItsMechanism) {
  const Model m = pressed(0.2);
  UmfpackSolver lu;
  try {
    solve_static_nonsymmetric(m, model_unknowns(m), lu);
    ADD_FAILURE() << "an unpinned block solved";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("the model has a mechanism"), std::string::npos)
        << e.what();
  }
}
