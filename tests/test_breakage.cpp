// Bond breakage (the modified Mohr-Coulomb criterion on each sub-spring) and the contacts broken
// bonds turn into: each checked against the closed-form force at which it must happen, and
// collisions against conservation of momentum and energy.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "drivers/run_explicit.hpp"
#include "explicit/ExplicitSolver.hpp"
#include "io/CaseFile.hpp"
#include "io/FrameWriter.hpp"
#include "model/Fragments.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;
using test::disk_pair; // two unit disks touching along x

namespace {

constexpr double kn = 1e9; // the builders' kn

ExplicitParams with_contacts(double friction = 0.5, double ks_ratio = 0.5) {
  ExplicitParams p;
  p.damping = 0;
  p.contacts = ContactParams{kn, ks_ratio * kn, friction};
  return p;
}

// Moves disk 1 by (dx, dy, dtheta) per step relative to disk 0 (held still), `steps` times.
class Drive {
public:
  explicit Drive(ExplicitSolver& s) : s_(s), u_(6, 0.0) {}
  void step(double dx, double dy, double dth) {
    const double d[3] = {dx, dy, dth};
    std::vector<double> v(6, 0.0);
    for (int c = 0; c < 3; ++c) {
      u_[3 + c] += d[c];
      v[3 + c] = d[c] / s_.dt();
    }
    s_.advance_kinematically(u_, v);
  }
  const std::vector<double>& u() const { return u_; }

private:
  ExplicitSolver& s_;
  std::vector<double> u_;
};

} // namespace

// Pulled apart, the bond breaks in tension once a sub-spring's stress F/2 / (w/2) reaches the
// tensile strength: F = sigma_t w, w = 2 min(R) = 2.
TEST(Breakage, TensionBreaksAtTheTensileStrength) {
  Model m = disk_pair(true);
  ASSERT_EQ(m.bonds.size(), 1u);
  m.law.tensile_strength = 3e6;
  ExplicitSolver s(m, test::free_dofs(m), with_contacts());
  Drive drive(s);
  const double step = 1e-5, at = 3e6 * 2 / kn; // extension at which F = sigma_t w
  double last_force = 0;
  while (s.broken_count() == 0 && drive.u()[3] < 2 * at) {
    last_force = s.bond_forces()[0].normal;
    drive.step(step, 0, 0);
  }
  ASSERT_EQ(s.broken_count(), 1u);
  EXPECT_EQ(s.broken()[0], BondBreak::tension);
  EXPECT_NEAR(drive.u()[3], at, step * (1 + 1e-9)) << "broke at the wrong extension";
  EXPECT_LT(last_force, 3e6 * 2);
  EXPECT_NEAR(s.breakage_energy(), 0.5 * kn * at * at, 0.5 * kn * (2 * at * step + step * step));
  // Broken and apart: nothing holds the disks together any more.
  drive.step(step, 0, 0);
  EXPECT_EQ(s.bond_forces()[0].normal, 0.0);
  ASSERT_NE(s.contacts(), nullptr);
  EXPECT_EQ(s.contacts()->touching(), 0u);
}

// Pressed together with N and then sheared, it breaks when tau = |Fs| / w reaches
// c - sigma tan(phi), sigma = -N / w: at |Fs| = c w + N tan(phi).
// Parameter: the friction angle phi (degrees).
class ShearBreak : public testing::TestWithParam<double> {};

TEST_P(ShearBreak, IsOnTheMohrCoulombLine) {
  const double phi_deg = GetParam();
  Model m = disk_pair(true, 0, 0.5);
  m.law.cohesion = 2e6;
  m.law.friction_angle = phi_deg * std::numbers::pi / 180;
  ExplicitSolver s(m, test::free_dofs(m), with_contacts());
  Drive drive(s);
  const double squeeze = 1e-3, N = kn * squeeze;
  drive.step(-squeeze, 0, 0);
  ASSERT_EQ(s.broken_count(), 0u);
  EXPECT_NEAR(s.bond_forces()[0].normal, -N, 1e-9 * N);
  const double step = 1e-6; // shear force steps of ks * step = 500 N
  // The pressure eases a little as the disks slide past each other (the bond lengthens): the
  // line is taken at the normal force of the step before the break.
  double before = 0, expected = 0;
  for (int k = 0; k < 100000 && s.broken_count() == 0; ++k) {
    before = std::abs(s.bond_forces()[0].shear);
    expected = 2e6 * 2 - s.bond_forces()[0].normal * std::tan(m.law.friction_angle);
    drive.step(0, step, 0);
  }
  ASSERT_EQ(s.broken_count(), 1u) << phi_deg;
  EXPECT_EQ(s.broken()[0], BondBreak::shear);
  EXPECT_LT(before, expected);
  EXPECT_GE(before + 0.5 * kn * step * (1 + 1e-9), expected) << phi_deg;
  // Still pressed: the pair is a contact now, carrying the load in compression.
  drive.step(0, 0, 0);
  ASSERT_NE(s.contacts(), nullptr);
  EXPECT_EQ(s.contacts()->touching(), 1u);
}

INSTANTIATE_TEST_SUITE_P(Breakage, ShearBreak, testing::Values(0.0, 30.0), [](const auto& i) {
  return test::param_name({{"phi", i.param}});
});

// Bending loads the two sub-springs oppositely (normal/2 +- M/d_b): one reaches the tensile
// strength when M = sigma_t (w/2) d_b, with no normal force at all.
TEST(Breakage, BendingBreaksOneSubSpring) {
  Model m = disk_pair(true, 0.5, 0.0);
  m.law.tensile_strength = 1e6;
  ExplicitSolver s(m, test::free_dofs(m), with_contacts());
  Drive drive(s);
  const double db = 0.5, kb = 0.25 * kn * db * db, M = 1e6 * 1.0 * db;
  const double step = 1e-6;
  double before = 0;
  while (s.broken_count() == 0 && drive.u()[5] < 1) {
    before = std::abs(s.bond_forces()[0].moment);
    drive.step(0, 0, step);
  }
  ASSERT_EQ(s.broken_count(), 1u);
  EXPECT_EQ(s.broken()[0], BondBreak::tension);
  EXPECT_LT(before, M);
  EXPECT_GE(before + kb * step * (1 + 1e-9), M);
}

// A broken bond's pair is a contact: it pushes back when pressed (kn times the overlap), and
// pulls not at all.
TEST(Breakage, BrokenBondPushesButDoesNotPull) {
  Model m = disk_pair(true);
  m.law.tensile_strength = 1e5;
  ExplicitSolver s(m, test::free_dofs(m), with_contacts());
  Drive drive(s);
  while (s.broken_count() == 0)
    drive.step(1e-5, 0, 0);
  drive.step(-drive.u()[3] - 2e-4, 0, 0); // back, and 2e-4 into the other disk
  ASSERT_EQ(s.contacts()->touching(), 1u);
  const auto f = s.contacts()->forces();
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NEAR(f[0].normal, kn * 2e-4, 1e-6 * kn * 2e-4);
  // The same force on the disks, along the line of centres: equal and opposite.
  drive.step(4e-4, 0, 0); // apart again
  EXPECT_EQ(s.contacts()->touching(), 0u);
  EXPECT_TRUE(s.contacts()->forces().empty());
}

// Pressed with a fixed overlap and slid along the tangent, the shear force grows by ks per unit
// slip until it reaches friction * kn * overlap, stays there, and friction's work is that force
// times the distance slid beyond the elastic part.
TEST(Breakage, CoulombFrictionCapsTheShearForce) {
  const double mu = 0.3, overlap = 1e-4;
  Model m = disk_pair(false); // touching in the reference packing: pressed in by the first step
  ExplicitSolver s(m, test::free_dofs(m), with_contacts(mu));
  Drive drive(s);
  drive.step(-overlap, 0, 0);
  const double step = 1e-6;
  const double cap = mu * kn * overlap, ks = 0.5 * kn;
  for (int k = 0; k < 200; ++k)
    drive.step(0, step, 0);
  const auto f = s.contacts()->forces();
  ASSERT_EQ(f.size(), 1u);
  // Sliding 2e-4 past each other eases the overlap by 1e-8 (1e-4 of it), hence the tolerances.
  EXPECT_NEAR(f[0].normal, kn * overlap, 2e-4 * kn * overlap);
  EXPECT_NEAR(std::abs(f[0].shear), mu * f[0].normal, 1e-12 * cap) << "not at the friction cap";
  // Friction's work joins the books a pass late, with the energies the pass returns: through 199.
  const double slid = 199 * step - cap / ks;
  EXPECT_NEAR(s.contacts()->dissipated(), cap * slid, 1e-3 * cap * slid);
}

// Two free disks collide head-on and bounce apart (no damping, no shear): momentum is kept
// exactly and the kinetic energy comes back to within the leapfrog's error.
TEST(Breakage, ElasticCollisionKeepsMomentumAndEnergy) {
  Model m = disk_pair(false);
  m.particles.x[1] = 2.5;
  ExplicitParams p = with_contacts(0.5, 0.0);
  p.safety = 0.05; // some 30 steps per contact, so the leapfrog's energy error is small
  ExplicitSolver s(m, test::free_dofs(m), p);
  // Start the disks towards each other through the state the leapfrog keeps: u = 0, v(-1/2).
  std::vector<double> u(6, 0.0), v = {1.0, 0, 0, -3.0, 0, 0};
  s.advance_kinematically(u, v);
  const double mass = m.particles.mass[0];
  const double ke0 = 0.5 * mass * (1.0 + 9.0), p0 = mass * (1.0 - 3.0);
  bool touched = false;
  for (int k = 0; k < 200000; ++k) {
    s.step();
    touched = touched || s.contacts()->touching() > 0;
    if (touched && s.contacts()->touching() == 0 && k % 10 == 0) break;
  }
  ASSERT_TRUE(touched);
  const auto vel = s.velocity();
  const double ke = 0.5 * mass * (vel[0] * vel[0] + vel[3] * vel[3]);
  EXPECT_NEAR(mass * (vel[0] + vel[3]), p0, 1e-9 * std::abs(p0));
  EXPECT_NEAR(ke, ke0, 2e-3 * ke0);
  EXPECT_LT(vel[0], 0) << "disk 0 bounced back";
  EXPECT_GT(vel[3], 0);
}

// The Verlet list holds every touching pair of a jostled random packing while no disk has moved
// half the skin (checked by brute force over all pairs), and asks for a rebuild once one has.
TEST(Breakage, VerletListMissesNoContact) {
  Model m;
  m.particles = test::random_disks(200, 200, 2, 4);
  m.law.kn = kn;
  const std::size_t n = m.particles.size();
  ExplicitParams p = with_contacts();
  p.skin = 0.8;
  ExplicitSolver s(m, test::free_dofs(m), p);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-0.19, 0.19); // |move| < 0.27 < skin / 2
  std::vector<double> u(3 * n, 0.0), v(3 * n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    u[3 * k] = U(rng), u[3 * k + 1] = U(rng);
  const long rebuilds = s.contacts()->rebuilds();
  s.advance_kinematically(u, v);
  EXPECT_EQ(s.contacts()->rebuilds(), rebuilds) << "rebuilt before half the skin was used";
  std::size_t touching = 0;
  const Particles& P = m.particles;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = P.x[j] + u[3 * j] - P.x[i] - u[3 * i];
      const double dy = P.y[j] + u[3 * j + 1] - P.y[i] - u[3 * i + 1];
      // Overlap counts beyond the packing's own (its overlapping neighbours start unloaded).
      const double d0 = std::hypot(P.x[j] - P.x[i], P.y[j] - P.y[i]);
      const double ref = std::max(0.0, P.radius[i] + P.radius[j] - d0);
      touching += std::sqrt(dx * dx + dy * dy) < P.radius[i] + P.radius[j] - ref;
    }
  ASSERT_GT(touching, n / 2);
  EXPECT_EQ(s.contacts()->touching(), touching);
  u[0] += 0.5; // one disk past half the skin
  s.advance_kinematically(u, v);
  EXPECT_EQ(s.contacts()->rebuilds(), rebuilds + 1);
}

// A case with strengths: `bdem explicit` breaks bonds under load and their pairs become contacts,
// and reports both.
TEST(Breakage, CaseWithStrengthsBreaksBondsAndReportsThem) {
  const CaseConfig c = parse_case(
      "[packing]\nN = 10\n[bonds]\nks_ratio = 0.2\ntensile_strength = 2e5\ncohesion = 4e5\n"
      "friction_angle = 30\n[test]\ndisplacement = 0.5\nvelocity = 1.0\n[explicit]\n"
      "max_steps = 4000\n",
      "breaking.toml");
  const ExplicitRun run = run_explicit_case(c, {});
  const auto broken = run.summary.at("broken_bonds").get<std::size_t>();
  EXPECT_GT(broken, 0u);
  EXPECT_LT(broken, run.summary.at("bonds").get<std::size_t>());
  EXPECT_GT(run.summary.at("contacts").at("rebuilds").get<long>(), 1);
  // Equal disks of d = 20 m: each broken bond's cross-section is 20 m.
  EXPECT_DOUBLE_EQ(run.summary.at("fracture_length").get<double>(), 20.0 * broken);
  EXPECT_GE(run.summary.at("fragments").at("count").get<std::size_t>(), 1u);
  // Without strengths nothing breaks and there are no contacts.
  const CaseConfig elastic = parse_case("[packing]\nN = 10\n[test]\ndisplacement = 0.5\nvelocity = "
                                        "1.0\n[explicit]\nmax_steps = 400\n",
                                        "elastic.toml");
  const ExplicitRun e = run_explicit_case(elastic, {});
  EXPECT_EQ(e.summary.at("broken_bonds").get<std::size_t>(), 0u);
  EXPECT_FALSE(e.summary.contains("contacts"));
}

// The books close: the walls' work equals the energy held plus what damping, friction and
// breakage took, within 2% (the bar), on a damped UCS loading without breakage and on one
// driven past failure.
// Parameter: "" (no strengths) or "breaking".
class EnergyBooks : public testing::TestWithParam<std::string> {};

TEST_P(EnergyBooks, ClosesWithAndWithoutBreakage) {
  const std::string base =
      "[packing]\nN = 10\n[bonds]\nks_ratio = 0.2\n[test]\ndisplacement = 0.5\nvelocity = 1.0\n"
      "[explicit]\nmax_steps = 3000\n";
  const std::string extra = GetParam();
  std::vector<std::string> sets;
  if (!extra.empty())
    sets = {"bonds.tensile_strength=2e5", "bonds.cohesion=4e5", "bonds.friction_angle=30"};
  const std::string& text = base;
  const ExplicitRun run = run_explicit_case(parse_case(text, "energy.toml", sets), {});
  const auto& e = run.summary.at("energy");
  const double work = e.at("wall_work").get<double>();
  ASSERT_GT(work, 0);
  // Without breakage the books close to round-off and the bonds' small geometric
  // nonlinearity (measured 8e-7); with it, to 0.5% (measured): breaking releases a bond's
  // energy of the step it breaks in, and contacts start within a step.
  const double bar = extra.empty() ? 1e-4 : 0.02;
  EXPECT_LT(std::abs(e.at("unaccounted").get<double>()), bar * work) << e.dump();
  EXPECT_GT(e.at("damping").get<double>(), 0);
  if (!extra.empty()) {
    EXPECT_GT(run.summary.at("broken_bonds").get<std::size_t>(), 0u);
    EXPECT_GT(e.at("breakage").get<double>(), 0);
    EXPECT_GT(e.at("friction").get<double>(), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Breakage, EnergyBooks, testing::Values("", "breaking"),
                         [](const auto& i) { return i.param.empty() ? "elastic" : i.param; });

// Fragments are the connected components of the intact bonds; the fracture length sums the broken
// bonds' widths. Checked on a lattice cut in two, a bonded pair (aspect ratio sqrt 5 from the
// second moments of two touching disks) and a fully broken lattice.
TEST(Fragments, ComponentsAreasAspectAndFractureLength) {
  Model two = disk_pair(true);
  FragmentStats s = find_fragments(two.particles, two.bonds, {BondBreak::none});
  ASSERT_EQ(s.fragments.size(), 1u);
  EXPECT_NEAR(s.fragments[0].aspect_ratio, std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(s.fragments[0].cx, 1.0, 1e-12);
  EXPECT_NEAR(s.fragments[0].area, 2 * std::numbers::pi, 1e-12);
  EXPECT_EQ(s.fracture_length, 0.0);

  const TrianglePacking t = test::triangle(8, 6);
  const Model lattice = test::bonded_lattice(t, 0.01);
  const Particles& P = lattice.particles;
  const Bonds& B = lattice.bonds;
  const double cut = 0.5 * t.width();
  std::vector<BondBreak> broken(B.size(), BondBreak::none);
  std::size_t left = 0, cuts = 0;
  for (std::size_t k = 0; k < P.size(); ++k)
    left += P.x[k] < cut;
  for (std::size_t b = 0; b < B.size(); ++b)
    if ((P.x[B.i[b]] < cut) != (P.x[B.j[b]] < cut)) broken[b] = BondBreak::tension, ++cuts;
  // Moved apart: the right half's centroid follows its displacement.
  std::vector<double> u(3 * P.size(), 0.0);
  for (std::size_t k = 0; k < P.size(); ++k)
    if (P.x[k] >= cut) u[3 * k] = 100;
  s = find_fragments(P, B, broken, u, DofLayout::disk2d());
  ASSERT_EQ(s.fragments.size(), 2u);
  EXPECT_EQ(s.fragments[0].disks + s.fragments[1].disks, P.size());
  EXPECT_TRUE(s.fragments[0].disks == left || s.fragments[1].disks == left);
  EXPECT_EQ(s.broken, cuts);
  EXPECT_NEAR(s.fracture_length, cuts * t.diameter, 1e-9);
  const int left_fragment = s.of_disk[0], right_fragment = s.of_disk[P.size() - 1];
  EXPECT_NE(left_fragment, right_fragment);
  for (std::size_t k = 0; k < P.size(); ++k)
    EXPECT_EQ(s.of_disk[k], P.x[k] < cut ? left_fragment : right_fragment) << k;
  const Fragment& right = s.fragments[s.of_disk[P.size() - 1]];
  EXPECT_GT(right.cx, cut + 100);
  // The same motion in a layout without rotations (ux, uy a particle) gives the same fragments.
  std::vector<double> u2(2 * P.size(), 0.0);
  for (std::size_t k = 0; k < P.size(); ++k)
    u2[2 * k] = u[3 * k];
  const FragmentStats s2 = find_fragments(P, B, broken, u2, DofLayout::point2d());
  ASSERT_EQ(s2.fragments.size(), 2u);
  EXPECT_EQ(s2.fragments[s2.of_disk[P.size() - 1]].cx, right.cx);
  EXPECT_THROW(find_fragments(P, B, broken, u2, DofLayout::disk2d()), std::invalid_argument);

  std::vector<BondBreak> all(B.size(), BondBreak::shear);
  s = find_fragments(P, B, all);
  EXPECT_EQ(s.fragments.size(), P.size());
  for (const Fragment& f : s.fragments)
    EXPECT_NEAR(f.aspect_ratio, 1.0, 1e-9);
}

// A frame's broken flags must number the bonds: a wrong count is refused before anything is
// written.
TEST(Breakage, FrameWithTheWrongNumberOfBrokenFlagsIsRefused) {
  const Model m = disk_pair(true);
  const std::string dir = ::testing::TempDir() + "bdem_broken_flags";
  FrameWriter w(dir, m);
  const std::vector<double> zero(6, 0.0);
  const std::vector<BondForce> forces(m.bonds.size(), BondForce{0, 0, 0});
  const std::vector<BondBreak> none;
  EXPECT_THROW(w.write_frame(0, 0.0, zero, zero, forces, &none), std::runtime_error);
}
