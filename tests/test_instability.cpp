// An unstable model (a stiffness matrix with a negative eigenvalue: the DLSM's free surface with a
// shear stiffness too negative, docs/dlsm.md) is refused by the static solve with where its
// unstable mode lives and the ks/kn at which that model loses definiteness, checked against a
// dense eigen-decomposition of the same matrices (Eigen, not CHOLMOD).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "assembly/assemble_stiffness.hpp"
#include "model/CubicPacking.hpp"
#include "solvers/CholmodSolver.hpp"
#include "statics/StaticSolve.hpp"
#include "statics/instability.hpp"
#include "tests/builders.hpp"

using namespace bdem;

namespace {

// A 4 x 6 x 4 block between UCS platens, pinned against the rigid modes the platens leave.
struct PressedBlock {
  Model m;
  DofMap dofs;
  explicit PressedBlock(double r) : m(test::cubic_dlsm_model(4, 6, 4, r)), dofs(0, m.layout, 0) {
    test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
    dofs = test::pressed_cubic_dofs(m, 4, 6, 4);
  }
  // Its K and that K's eigenvalues and vectors (dense).
  SymmetricMatrix K() const {
    StiffnessAssembler a(m, dofs);
    a.assemble();
    return a.matrix();
  }
  static Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(const SymmetricMatrix& K) {
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(K.n, K.n);
    for (long c = 0; c < K.n; ++c)
      for (long k = K.colptr[c]; k < K.colptr[c + 1]; ++k)
        D(K.rowind[k], c) = D(c, K.rowind[k]) = K.values[k];
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(D);
  }
};

TEST(Instability, TheStaticSolveSaysWhereAndFromWhichKsItIsUnstable) {
  const PressedBlock b(-0.6);
  CholmodSolver solver("amd");
  std::string what;
  try {
    solve_static(b.m, b.dofs, solver);
    ADD_FAILURE() << "an unstable model was solved";
  } catch (const ModelError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("not positive definite"), std::string::npos) << what;
  EXPECT_NE(what.find("faces"), std::string::npos) << what;
  const auto at = what.find("stable for ks/kn above ");
  ASSERT_NE(at, std::string::npos) << what;
  const double limit = std::stod(what.substr(at + 23));
  EXPECT_GT(limit, -0.6);
  EXPECT_LT(limit, 0.0);
  // The dense spectrum changes sign there: definite just above, not just below.
  const auto lowest = [](double r) {
    const PressedBlock p(r);
    const auto es = PressedBlock::eigen(p.K());
    return es.eigenvalues()[0] / es.eigenvalues().maxCoeff();
  };
  EXPECT_GT(lowest(limit + 2e-4), 0.0) << limit;
  EXPECT_LT(lowest(limit - 2e-4), 0.0) << limit;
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

// A stable model is not touched by any of this: the same block at ks/kn = -0.3 solves.
TEST(Instability, AStableNegativeShearBlockSolves) {
  const PressedBlock b(-0.3);
  CholmodSolver solver("amd");
  const StaticResult r = solve_static(b.m, b.dofs, solver);
  EXPECT_LT(r.force_residual, 1e-9);
}

} // namespace
