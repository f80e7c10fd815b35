// Segment walls of explicit runs: a moving wall and a free disk against the closed forms of a
// collision with an infinitely heavy wall; wall forces, friction and the energy books.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "explicit/ExplicitSolver.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;
using test::one_disk; // a disk of radius 1 m

namespace {

ExplicitParams undamped() {
  ExplicitParams p;
  p.damping = 0;
  p.safety = 0.05; // tens of steps per impact
  return p;
}

// Runs until the disk has touched a wall and left it again.
void run_through_impact(ExplicitSolver& s) {
  bool touched = false;
  for (int k = 0; k < 1000000; ++k) {
    s.step();
    touched = touched || s.segment_walls()->touching() > 0;
    if (touched && s.segment_walls()->touching() == 0) return;
  }
  FAIL() << "no impact";
}

} // namespace

// A heavy wall moving at v meets a disk at rest: the disk leaves at 2v along the wall's normal,
// the wall's work is the disk's kinetic energy, and the impulse on the wall is the disk's momentum.
// Parameter: the angle of the wall's normal from +x (degrees).
class MovingWall : public testing::TestWithParam<double> {};

TEST_P(MovingWall, SendsADiskOffAtTwiceItsSpeed) {
  const double angle_deg = GetParam();
  // The wall through (-1.5, 0), its normal at `angle` from +x, moving along +x at 0.5 m/s.
  const double a = angle_deg * std::numbers::pi / 180, nx = std::cos(a), ny = std::sin(a);
  Model m = one_disk(0, 0);
  SegmentWall w;
  w.name = "cutter";
  w.ax = -1.5 - 5 * ny, w.ay = 5 * nx;
  w.bx = -1.5 + 5 * ny, w.by = -5 * nx;
  w.vx = 0.5;
  m.segments = {w};
  ExplicitSolver s(m, test::free_dofs(m), undamped());
  double impulse_x = 0, impulse_y = 0;
  bool touched = false;
  for (int k = 0; k < 1000000; ++k) {
    s.step();
    impulse_x += s.segment_walls()->wall_forces()[0].fx * s.dt();
    impulse_y += s.segment_walls()->wall_forces()[0].fy * s.dt();
    touched = touched || s.segment_walls()->touching() > 0;
    if (touched && s.segment_walls()->touching() == 0) break;
  }
  ASSERT_TRUE(touched);
  const auto v = s.velocity();
  // Frictionless: the disk leaves along the normal, at twice the wall's normal speed.
  const double vn = 2 * 0.5 * nx;
  EXPECT_NEAR(v[0], vn * nx, 2e-3) << angle_deg;
  EXPECT_NEAR(v[1], vn * ny, 2e-3) << angle_deg;
  const double mass = m.particles.mass[0];
  EXPECT_NEAR(impulse_x, -mass * v[0], 1e-6 * mass) << "the wall's push is the disk's momentum";
  EXPECT_NEAR(impulse_y, -mass * v[1], 1e-6 * mass);
  const EnergyBalance e = s.energy();
  EXPECT_NEAR(e.work, e.kinetic, 1e-2 * e.kinetic) << angle_deg;
  EXPECT_LT(std::abs(e.unaccounted()), 1e-2 * e.work);
}

INSTANTIATE_TEST_SUITE_P(SegmentWalls, MovingWall, testing::Values(0.0, 30.0), [](const auto& i) {
  return test::param_name({{"angle", i.param}});
});

// A segment's ends are rounded: a disk moving along the wall's line onto its end comes straight
// back.
TEST(SegmentWalls, EndsAreRounded) {
  Model m = one_disk(0, 0);
  SegmentWall w;
  w.ax = 2, w.ay = 0, w.bx = 10, w.by = 0; // along +x, its end at x = 2
  m.segments = {w};
  ExplicitSolver s(m, test::free_dofs(m), undamped());
  s.advance_kinematically({0, 0, 0}, {1.0, 0, 0}); // towards the end at 1 m/s
  run_through_impact(s);
  const auto v = s.velocity();
  EXPECT_NEAR(v[0], -1.0, 2e-3);
  EXPECT_NEAR(v[1], 0.0, 1e-9);
}

// Pressed into a wall and dragged along it, the disk meets friction: the shear force settles at
// friction x normal force, the wall feels both (equal and opposite), and friction's work is the cap
// times the distance slid beyond the elastic part.
TEST(SegmentWalls, FrictionAndTheForceOnTheWall) {
  const double overlap = 1e-4, mu = 0.4, kn = 1e9, ks = 5e8;
  Model m = one_disk(0, 1 - overlap);
  SegmentWall floor;
  floor.ax = -10, floor.ay = 0, floor.bx = 10, floor.by = 0;
  floor.kn = kn, floor.ks = ks, floor.friction = mu;
  m.segments = {floor};
  ExplicitSolver s(m, test::free_dofs(m), undamped());
  const double step = 1e-6;
  std::vector<double> u = {0, 0, 0};
  for (int k = 1; k <= 100; ++k) {
    u[0] = k * step; // sliding to +x without turning
    s.advance_kinematically(u, {step / s.dt(), 0, 0});
  }
  const auto f = s.segment_walls()->wall_forces()[0];
  const double cap = mu * kn * overlap;
  EXPECT_NEAR(f.fy, -kn * overlap, 1e-9 * kn * overlap) << "the disk pushes the floor down";
  EXPECT_NEAR(f.fx, cap, 1e-9 * cap) << "and drags it along +x";
  // Friction's work joins the books a pass late, with the energies the pass returns: through 99.
  EXPECT_NEAR(s.segment_walls()->dissipated(), cap * (99 * step - cap / ks), 1e-6 * cap * 1e-4);
}

// A disk squeezed between a fixed floor and a ceiling coming down at a constant speed: the
// ceiling's work is the energy held at every step (undamped, both contacts linear while they
// press), not only once the contact is over; the books hold the energies and the work at the
// same step.
TEST(SegmentWalls, WorkIsTheEnergyHeldAtEveryStep) {
  Model m = one_disk(0, 1);
  SegmentWall floor, ceiling;
  floor.ax = -10, floor.ay = 0, floor.bx = 10, floor.by = 0, floor.kn = 1e9;
  ceiling = floor;
  ceiling.ay = ceiling.by = 2;
  ceiling.vy = -0.01;
  m.segments = {floor, ceiling};
  ExplicitSolver s(m, test::free_dofs(m), undamped());
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    s.step();
    const EnergyBalance e = s.energy();
    if (k >= 10) worst = std::max(worst, std::abs(e.unaccounted()) / e.work);
  }
  EXPECT_GT(s.energy().work, 0);
  EXPECT_LT(worst, 1e-9);
}
