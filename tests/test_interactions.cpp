// Every interaction's action, tangent and energy against each other: the action is the gradient
// of the energy (finite differences) and the tangent the gradient of the action (exact for these
// linear laws), tuple by tuple; the wall springs' reactions balance the forces they put on the
// disks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "interactions/bonded_disk.hpp"
#include "interactions/law_registry.hpp"
#include "interactions/wall_spring.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {
// The internal force of tuple k alone at u (a full vector).
std::vector<double> action(const Interaction& in, std::size_t k, const std::vector<double>& u) {
  std::vector<double> r(u.size(), 0.0);
  in.add_internal_force(k, u.data(), r.data());
  return r;
}

void expect_consistent(const Interaction& in, std::size_t particles) {
  const int nc = in.layout().components;
  const std::size_t n = particles * static_cast<std::size_t>(nc);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1e-3, 1e-3);
  std::vector<double> u(n), du(n);
  for (std::size_t a = 0; a < n; ++a)
    u[a] = U(rng), du[a] = U(rng);
  std::vector<std::int32_t> ids(static_cast<std::size_t>(in.max_arity()));
  ASSERT_GT(in.size(), 0u);
  for (std::size_t k = 0; k < in.size(); ++k) {
    const int arity = in.particles(k, ids.data());
    ASSERT_GE(arity, 1);
    ASSERT_LE(arity, in.max_arity());
    const int m = arity * nc;
    std::vector<double> K(static_cast<std::size_t>(m * m));
    in.tangent(k, K.data());
    // The tangent is symmetric (these laws have an energy) and is the action's gradient.
    const auto at = [&](int a) { return static_cast<std::size_t>(ids[a / nc]) * nc + a % nc; };
    const auto r0 = action(in, k, u);
    std::vector<double> u1 = u;
    for (std::size_t a = 0; a < n; ++a)
      u1[a] += du[a];
    const auto r1 = action(in, k, u1);
    double scale = 0;
    for (double v : K)
      scale = std::max(scale, std::abs(v));
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b)
        EXPECT_NEAR(K[a * m + b], K[b * m + a], 1e-14 * scale);
    for (int a = 0; a < m; ++a) {
      double Kdu = 0;
      for (int b = 0; b < m; ++b)
        Kdu += K[b * m + a] * du[at(b)];
      EXPECT_NEAR(r1[at(a)] - r0[at(a)], Kdu, 1e-9 * scale * 1e-3) << in.style() << " " << k;
    }
    // Nothing outside the tuple's particles moves.
    double inside = 0, total = 0;
    for (int a = 0; a < m; ++a)
      inside += std::abs(r1[at(a)]);
    for (double v : r1)
      total += std::abs(v);
    EXPECT_DOUBLE_EQ(inside, total);
    // The action is the energy's gradient: E(u + h du) - E(u - h du) = 2 h r . du.
    const double h = 1e-3;
    std::vector<double> up = u, um = u;
    for (std::size_t a = 0; a < n; ++a)
      up[a] += h * du[a], um[a] -= h * du[a];
    const auto rm = action(in, k, u);
    double rdu = 0;
    for (std::size_t a = 0; a < n; ++a)
      rdu += rm[a] * du[a];
    EXPECT_NEAR(in.energy(k, up.data()) - in.energy(k, um.data()), 2 * h * rdu, 1e-9 * scale * 1e-6)
        << in.style() << " " << k;
  }
}
} // namespace

// ks/kn = r and dwr: shear and bending, neither (rotations eliminated), bending alone.
class BondedDiskAgreement : public testing::TestWithParam<std::pair<double, double>> {};

TEST_P(BondedDiskAgreement, ActionTangentAndEnergyAgree) {
  const auto [r, dwr] = GetParam();
  const Model m = test::triangle_model(5, 1.01, r, dwr);
  const BondedDiskBonds bonds(m);
  EXPECT_EQ(bonds.style(), "bonded_disk");
  EXPECT_EQ(bonds.layout().components, 3);
  expect_consistent(bonds, m.particles.size());
  // The tangent is the law's B^T D B and the force the law's.
  const BondedDiskLaw law(m.law);
  double K[36];
  bonds.tangent(4, K);
  const Matrix6 Kb = law.stiffness(law.frame(m, 4));
  for (int a = 0; a < 36; ++a)
    EXPECT_EQ(K[a], Kb.data()[a]);
}

INSTANTIATE_TEST_SUITE_P(Interactions, BondedDiskAgreement,
                         testing::Values(std::pair{0.3, 0.5}, std::pair{0.0, 0.0},
                                         std::pair{0.0, 0.7}),
                         [](const auto& i) {
                           return test::param_name({{"r", i.param.first}, {"dwr", i.param.second}});
                         });

// Parameter: points (ux, uy), else disks (ux, uy, theta).
class WallSpringsLayout : public testing::TestWithParam<bool> {};

TEST_P(WallSpringsLayout, ActionTangentEnergyAndReactions) {
  Model m = test::triangle_model(5, 0.01, 0.2, 0.0);
  const Bounds b = disk_bounds(m.particles);
  m.walls = {Wall{"bottom", 0, 1, b.ymin, 2e9, 1e-3, 2e-3},
             Wall{"slope", 0.6, -0.8, 0.6 * b.xmax - 0.8 * b.ymax - 40, 1e9, -1e-3, 0}};
  m.wall_contacts = find_wall_contacts(m.particles, m.walls, 50);
  const DofLayout L = GetParam() ? DofLayout::point2d() : DofLayout::disk2d();
  const WallSprings walls(m.walls, m.wall_contacts, L);
  expect_consistent(walls, m.particles.size());
  // What the springs push the disks with, the disks push the walls back with.
  const std::size_t n = m.particles.size() * static_cast<std::size_t>(L.components);
  std::vector<double> u(n, 0.0), r(n, 0.0);
  for (std::size_t a = 0; a < n; ++a)
    u[a] = 1e-4 * std::sin(static_cast<double>(a));
  for (std::size_t k = 0; k < walls.size(); ++k)
    walls.add_internal_force(k, u.data(), r.data());
  const auto R = walls.reactions(u.data());
  double fx = 0, fy = 0;
  for (const WallReaction& w : R)
    fx += w.fx, fy += w.fy;
  double rx = 0, ry = 0;
  for (std::size_t p = 0; p < m.particles.size(); ++p)
    rx += r[p * L.components], ry += r[p * L.components + 1];
  EXPECT_NEAR(fx, rx, 1e-9 * std::abs(rx));
  EXPECT_NEAR(fy, ry, 1e-9 * std::abs(ry));
  ASSERT_EQ(R.size(), 2u);
  EXPECT_NEAR(R[0].normal, -(R[0].fx * m.walls[0].nx + R[0].fy * m.walls[0].ny), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Interactions, WallSpringsLayout, testing::Bool(),
                         [](const auto& i) { return i.param ? "point2d" : "disk2d"; });

TEST(LawRegistry, NamesTheRegisteredLawsAndRefusesOthers) {
  const auto names = bond_law_names();
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), "bonded_disk");
  for (const std::string& n : names)
    EXPECT_EQ(bond_law_style(n).name, n);
  try {
    bond_law_style("bonded_disks");
    ADD_FAILURE() << "an unknown law was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bonds.law"), std::string::npos) << what;
    EXPECT_NE(what.find("\"bonded_disks\""), std::string::npos) << what;
    for (const std::string& n : names)
      EXPECT_NE(what.find("\"" + n + "\""), std::string::npos) << what;
  }
}

TEST(LawRegistry, BondedDiskEliminatesRotationsOnlyWithoutShearAndBending) {
  const BondLawStyle& s = bond_law_style("bonded_disk");
  EXPECT_TRUE(s.layout.same_as(DofLayout::disk2d()));
  BondLawParams p;
  for (const auto& [ks, dwr] : {std::pair{0.0, 0.0}, std::pair{0.3, 0.0}, std::pair{0.0, 0.5}}) {
    p.ks = ks * p.kn;
    p.dwr = dwr;
    EXPECT_EQ(s.stiff_components(p), ks == 0 && dwr == 0 ? 0b011 : 0b111);
    // A uniform rotation is free when only the bending springs hold the rotations.
    EXPECT_EQ(s.floating_components(p), ks == 0 && dwr != 0 ? 0b100 : 0);
    EXPECT_NO_THROW(s.check(p));
  }
  // The registry's bonds are the law's.
  const Model m = test::triangle_model(4, 0.01, 0.2, 0.3);
  const auto bonds = s.bonds(m);
  EXPECT_EQ(bonds->style(), "bonded_disk");
  EXPECT_EQ(bonds->size(), m.bonds.size());
}

// Every law gives the explicit solver its dynamic bonds, on its own layout: one per bond,
// unloaded and intact, each joining its two particles; the bonded disk's refuse particles without
// rotations. The 3D laws on a cubic block, the 2D ones on a triangle lattice.
TEST(LawRegistry, EveryLawGivesItsDynamicBonds) {
  for (const std::string& name : bond_law_names()) {
    const BondLawStyle& s = bond_law_style(name);
    Model m = s.layout.dim == 3 ? test::cubic_dlsm_model(3, 3, 3, 0.2)
                                : test::triangle_model(4, 0.01, 0.0, 0.0);
    m.law.name = name;
    m.layout = s.layout;
    const auto d = s.dynamics(m);
    EXPECT_EQ(d->style(), name);
    ASSERT_EQ(d->forces().size(), m.bonds.size()) << name;
    EXPECT_EQ(d->broken_count(), 0u) << name;
    for (std::size_t b = 0; b < m.bonds.size(); ++b) {
      EXPECT_EQ(d->forces()[b].normal, 0.0) << name;
      EXPECT_TRUE(d->joins(m.bonds.i[b], m.bonds.j[b])) << name << " bond " << b;
      EXPECT_TRUE(d->joins(m.bonds.j[b], m.bonds.i[b])) << name << " bond " << b;
    }
    EXPECT_FALSE(d->joins(0, static_cast<std::int32_t>(m.particles.size() - 1))) << name;
  }
  Model points = test::triangle_model(4, 0.01, 0.0, 0.0);
  points.layout = DofLayout::point2d();
  EXPECT_THROW(bond_law_style("bonded_disk").dynamics(points), std::invalid_argument);
}
