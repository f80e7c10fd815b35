// The explicit DLSM's stable time step without an assembled K (DlsmDynamics::add_stiffness_bound):
// its lambda bound is at least the true lambda_max(M^-1 K) (the dense spectrum of a small block)
// and at least Gershgorin's on the assembled K, within a stated factor of the truth; the run with
// it is stable (undamped at the full limit, the leapfrog's energy stays bounded); a 2D law keeps
// the assembled path to the bit.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "assembly/assemble_stiffness.hpp"
#include "explicit/ExplicitSolver.hpp"
#include "tests/builders.hpp"

using namespace bdem;

namespace {

// lambda = (2 / dt_crit)^2, the bound the time step came from.
double lambda_of(const Model& m, const DofMap& dofs, bool assembled) {
  ExplicitParams p;
  p.assembled_bound = assembled;
  const ExplicitSolver s(m, dofs, p);
  return 4 / (s.critical_dt() * s.critical_dt());
}

// The largest eigenvalue of M^-1 K over the unknowns, from the dense assembled K.
double dense_lambda_max(const Model& m, const DofMap& dofs) {
  StiffnessAssembler a(m, dofs);
  a.assemble();
  const SymmetricMatrix& K = a.matrix();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(K.n, K.n);
  for (long c = 0; c < K.n; ++c)
    for (long k = K.colptr[c]; k < K.colptr[c + 1]; ++k)
      D(K.rowind[k], c) = D(c, K.rowind[k]) = K.values[k];
  Eigen::VectorXd s(K.n); // M^-1/2 (translations only: the particles' masses)
  for (std::size_t p = 0; p < m.particles.size(); ++p)
    for (int c = 0; c < 3; ++c)
      if (dofs.active(p, c)) s(dofs.index(p, c)) = 1 / std::sqrt(m.particles.mass[p]);
  const Eigen::MatrixXd A = s.asDiagonal() * D * s.asDiagonal();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

TEST(DlsmTimeStep, BoundIsAboveTheTrueLambdaAndGershgorinsWithinAFactor) {
  for (const double r : {0.5, 0.2, 0.0, -0.2, -0.5}) {
    Model m = test::cubic_dlsm_model(4, 5, 3, r);
    test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
    for (const bool pinned : {true, false}) {
      const DofMap dofs = pinned ? test::pressed_cubic_dofs(m, 4, 5, 3) : model_unknowns(m);
      const double truth = dense_lambda_max(m, dofs);
      const double gershgorin = lambda_of(m, dofs, true), bound = lambda_of(m, dofs, false);
      std::printf("ks/kn %+.1f %s: lambda_max %.6g, Gershgorin %.6g (x%.3f), bond bound %.6g "
                  "(x%.3f; dt %.3f of Gershgorin's)\n",
                  r, pinned ? "pinned" : "free  ", truth, gershgorin, gershgorin / truth, bound,
                  bound / truth, std::sqrt(gershgorin / bound));
      EXPECT_GE(gershgorin, truth * (1 - 1e-12)) << r;
      EXPECT_GE(bound, gershgorin * (1 - 1e-12)) << r;
      // The stated factor (docs/dlsm.md): within 2.7 of the truth in lambda (sqrt 2.7 = 1.64 in
      // dt) over ks/kn in [-0.5, 0.5].
      EXPECT_LE(bound, 2.7 * truth) << r;
      // Without shear springs every block between two particles comes from one bond, so the
      // bond-by-bond bound is Gershgorin's itself.
      if (r == 0) {
        EXPECT_NEAR(bound / gershgorin, 1, 1e-12);
      }
    }
  }
}

// Undamped at the full limit (safety 1), the leapfrog of a linear model conserves its energy: the
// books close and the kinetic energy stays below what the platens put in, over many periods of
// the highest mode.
TEST(DlsmTimeStep, AnUndampedRunAtTheLimitIsStable) {
  Model m = test::cubic_dlsm_model(4, 6, 4, -0.2);
  test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
  const DofMap dofs = test::pressed_cubic_dofs(m, 4, 6, 4);
  ExplicitParams p;
  p.damping = 0;
  p.safety = 1;
  ExplicitSolver s(m, dofs, p);
  for (std::size_t w = 0; w < m.walls.size(); ++w)
    s.set_wall_displacement(w, m.walls[w].ux, m.walls[w].uy);
  for (int k = 0; k < 5000; ++k)
    s.step();
  const EnergyBalance e = s.energy();
  ASSERT_GT(e.initial, 0);
  EXPECT_LT(e.kinetic, e.initial);
  EXPECT_LT(std::abs(e.unaccounted()), 1e-9 * e.initial);
}

// A 2D law has no bound of its own: the assembled path, to the bit.
TEST(DlsmTimeStep, TwoDimensionalLawsKeepTheAssembledBound) {
  const Model m = test::t10_ucs_model(0.5, 0.3);
  const DofMap dofs = test::free_dofs(m);
  EXPECT_EQ(lambda_of(m, dofs, false), lambda_of(m, dofs, true));
}

} // namespace
