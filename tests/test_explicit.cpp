// The explicit solver: conservation, stability limit, objectivity of the bond law, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "explicit/ExplicitSolver.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;
using test::triangle_model; // the free bonded clusters (no walls) of these tests

namespace {
// Drives the solver along an exact rigid rotation at rate w about (cx, cy) for `steps` steps,
// with v(n+1/2) = (u(n+1) - u(n)) / dt as the leapfrog has it. Returns the angle turned.
double rotate_rigidly(ExplicitSolver& s, const Particles& P, double w, double cx, double cy,
                      int steps) {
  std::vector<double> u(3 * P.size()), v(3 * P.size());
  const double chord = 2 * std::sin(w * s.dt() / 2) / s.dt();
  for (int k = 1; k <= steps; ++k) {
    const double a = w * s.dt() * k, amid = w * s.dt() * (k - 0.5);
    for (std::size_t p = 0; p < P.size(); ++p) {
      const double rx = P.x[p] - cx, ry = P.y[p] - cy;
      u[3 * p] = std::cos(a) * rx - std::sin(a) * ry - rx;
      u[3 * p + 1] = std::sin(a) * rx + std::cos(a) * ry - ry;
      u[3 * p + 2] = a;
      v[3 * p] = -chord * (std::sin(amid) * rx + std::cos(amid) * ry);
      v[3 * p + 1] = chord * (std::cos(amid) * rx - std::sin(amid) * ry);
      v[3 * p + 2] = w;
    }
    s.advance_kinematically(u, v);
  }
  return w * s.dt() * steps;
}

double max_bond_force(const ExplicitSolver& s) {
  double f = 0;
  for (const auto& b : s.bond_forces())
    f = std::max({f, std::abs(b.normal), std::abs(b.shear), std::abs(b.moment) / 10});
  return f;
}
} // namespace

TEST(Explicit, UndampedFreeVibrationConservesEnergy) {
  const Model m = triangle_model(6, 0.01, 0.3, 0.5);
  const DofMap all = test::free_dofs(m);
  ExplicitParams p;
  p.damping = 0;
  // Default safety (0.8 of the limit). total_energy() is the leapfrog's own invariant
  // (1/2 v(n-1/2) M v(n+1/2) + elastic), so what remains is the law's geometric nonlinearity.
  ExplicitSolver s(m, all, p);
  // Kick every particle: small random velocities (a mix of all modes).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1e-3, 1e-3);
  std::vector<double> u0(3 * m.particles.size(), 0.0), v0(3 * m.particles.size());
  for (auto& v : v0)
    v = U(rng);
  s.advance_kinematically(u0, v0); // start from rest position with velocity v0
  s.step();
  const double e0 = s.total_energy();
  ASSERT_GT(e0, 0);
  double worst = 0;
  for (int k = 0; k < 10000; ++k) {
    s.step();
    worst = std::max(worst, std::abs(s.total_energy() - e0) / e0);
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(max_bond_force(s), 0); // it really vibrated
}

TEST(Explicit, TimeStepAboveTheLimitIsRefusedAndTheLimitIsStable) {
  const Model m = triangle_model(6, 0.01, 0.2, 0.5);
  const DofMap all = test::free_dofs(m);
  const double limit = ExplicitSolver(m, all, {}).critical_dt();
  ASSERT_GT(limit, 0);
  ExplicitParams too_big;
  too_big.dt = 1.01 * limit;
  try {
    ExplicitSolver s(m, all, too_big);
    FAIL() << "a time step above the limit was accepted";
  } catch (const UnstableTimeStep& e) {
    EXPECT_NE(std::string(e.what()).find("stability limit"), std::string::npos) << e.what();
  }
  ExplicitParams at;
  at.dt = limit;
  at.damping = 0;
  ExplicitSolver s(m, all, at);
  std::vector<double> u0(3 * m.particles.size(), 0.0), v0(u0.size(), 0.0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1e-3, 1e-3);
  for (auto& v : v0)
    v = U(rng);
  s.advance_kinematically(u0, v0);
  s.step();
  const double e0 = s.total_energy();
  for (int k = 0; k < 10000; ++k)
    s.step();
  EXPECT_TRUE(std::isfinite(s.total_energy()));
  EXPECT_LT(std::abs(s.total_energy() - e0) / e0, 0.5); // bounded: no exponential growth
  // safety = 1 takes the limit itself.
  ExplicitParams full;
  full.safety = 1.0;
  EXPECT_DOUBLE_EQ(ExplicitSolver(m, all, full).dt(), limit);
}

// dGap / d: nearest neighbours, and long-range bonds with large gaps.
class RigidRotation : public testing::TestWithParam<double> {};

TEST_P(RigidRotation, LeavesBondsUnloaded) {
  // Drive a free cluster along an exact rigid rotation about an arbitrary point; with mid-gap
  // lever arms the bonds must stay unloaded, including long-range bonds with large gaps.
  const double gap_over_d = GetParam();
  const Model m = triangle_model(5, gap_over_d, 0.4, 0.6);
  const DofMap all = test::free_dofs(m);
  ExplicitSolver s(m, all, {});
  const double turned = rotate_rigidly(s, m.particles, 2e-3, 37, -12, 2000); // radians
  const double resisted = 1e9 * 20 * turned; // a bond force if that turn were resisted
  EXPECT_LT(max_bond_force(s), 1e-9 * resisted) << "dGap/d " << gap_over_d;
}

INSTANTIATE_TEST_SUITE_P(Explicit, RigidRotation, testing::Values(0.01, 1.01), [](const auto& i) {
  return test::param_name({{"gap_over_d", i.param}});
});

TEST(Explicit, LiteralLeverArmsMakeRigidRotationShearGappedBonds) {
  // The contrast that shows the test above can fail: Eq. 11's literal arms give shear = gap *
  // rotation, so long-range (gapped) bonds load up under the same rigid rotation.
  const Model m = triangle_model(5, 1.01, 0.4, 0.0, ShearLever::Radius);
  const DofMap all = test::free_dofs(m);
  ExplicitSolver s(m, all, {});
  const double angle = rotate_rigidly(s, m.particles, 1e-3, 0, 0, 100);
  const auto F = s.bond_forces();
  for (std::size_t b = 0; b < F.size(); ++b)
    EXPECT_NEAR(F[b].shear, m.law.ks * m.bonds.gap[b] * angle, 1e-6 * m.law.ks * 20 * angle) << b;
}

TEST(Explicit, SameRunIsBitIdentical) {
  // Large enough for the threaded passes to run in parallel.
  Model m = triangle_model(100, 0.01, 0.2, 0.5);
  test::add_bottom_wall(m, 1e9);
  const DofMap dofs = test::free_dofs(m);
  auto run = [&] {
    ExplicitSolver s(m, dofs, {});
    for (int k = 0; k < 100; ++k) {
      s.set_wall_displacement(0, 0, 1e-4 * k);
      s.step();
    }
    return std::make_pair(s.displacement(), s.unbalanced_ratio());
  };
  const auto a = run(), b = run();
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
}
