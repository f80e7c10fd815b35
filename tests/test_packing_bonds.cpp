// Packing geometry and bond formation (Eq. 12) against the paper's contact numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "model/Bonds.hpp"
#include "model/TrianglePacking.hpp"
#include "tests/builders.hpp"

using namespace bdem;

namespace {
double cn_of(int N, double gap_over_d) {
  const Model m = test::bonded_lattice(test::triangle(N), gap_over_d);
  return contact_number(m.particles.size(), m.bonds.size());
}
} // namespace

TEST(TrianglePacking, GeometryMatchesThePaper) {
  const TrianglePacking t = test::triangle(20);
  const Particles p = t.build();
  EXPECT_EQ(p.size(), 10u * 20 + 10u * 19);
  const Bounds b = disk_bounds(p);
  EXPECT_NEAR(b.xmin, 0, 1e-12);
  EXPECT_NEAR(b.width(), t.width(), 1e-9);
  EXPECT_NEAR(b.height(), t.height(), 1e-9);
  EXPECT_NEAR(t.height(), 19 * 20 * std::sqrt(3.0) / 2 + 20, 1e-9);
  // Symmetric about x = W/2: every disk has a mirror image.
  for (std::size_t k = 0; k < p.size(); ++k) {
    bool mirrored = false;
    for (std::size_t q = 0; q < p.size() && !mirrored; ++q)
      mirrored = std::abs(p.x[q] - (t.width() - p.x[k])) < 1e-9 && std::abs(p.y[q] - p.y[k]) < 1e-9;
    ASSERT_TRUE(mirrored) << "particle " << k;
  }
  EXPECT_NEAR(p.mass[0], 2700 * M_PI * 100, 1e-6);
  EXPECT_NEAR(p.inertia[0], 0.5 * p.mass[0] * 100, 1e-6);
}

TEST(Bonds, ContactNumbersOfThePaper) {
  EXPECT_NEAR(cn_of(20, 0.01), 5.60, 0.005);
  EXPECT_NEAR(cn_of(20, 1.01), 16.12, 0.005);
  EXPECT_NEAR(cn_of(100, 0.01), 5.92, 0.005);
  EXPECT_NEAR(cn_of(100, 1.01), 17.62, 0.005);
}

TEST(Bonds, CellGridFindsExactlyTheBruteForcePairs) {
  // An irregular cloud: perturbed lattice with mixed radii, against the all-pairs definition.
  Particles p;
  unsigned s = 7;
  auto rnd = [&] { return (s = s * 1103515245u + 12345u) / 4294967296.0; };
  for (int r = 0; r < 15; ++r)
    for (int c = 0; c < 15; ++c)
      p.add(c * 2.0 + 0.3 * rnd(), r * 2.0 + 0.3 * rnd(), 0.6 + 0.4 * rnd(), 1);
  const double gap = 0.35;
  const Bonds b = find_bonds(p, gap);
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double l = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
      if (l - p.radius[i] - p.radius[j] < gap) {
        ASSERT_LT(k, b.size());
        EXPECT_EQ(b.i[k], static_cast<int>(i));
        EXPECT_EQ(b.j[k], static_cast<int>(j));
        EXPECT_NEAR(b.length[k], l, 1e-12);
        EXPECT_NEAR(b.nx[k] * b.nx[k] + b.ny[k] * b.ny[k], 1, 1e-12);
        ++k;
      }
    }
  EXPECT_EQ(k, b.size());
}

TEST(Bonds, TargetContactNumberFindsTheGap) {
  const Particles p = test::triangle(20).build();
  // Lattice shells are ties: the target lands on a whole shell.
  for (double cn : {5.6, 16.12}) {
    const auto g = gap_for_contact_number(p, cn);
    EXPECT_NEAR(g.cn, cn, 0.005);
    EXPECT_NEAR(contact_number(p.size(), find_bonds(p, g.gap).size()), cn, 0.005);
  }
  // A target between shells takes the nearer one.
  EXPECT_NEAR(gap_for_contact_number(p, 6.5).cn, 5.6, 0.005);
  // Without ties the k-th gap is hit exactly: k = round(CN n / 2) bonds.
  Particles q;
  unsigned s = 3;
  auto rnd = [&] { return (s = s * 1103515245u + 12345u) / 4294967296.0; };
  for (int r = 0; r < 30; ++r)
    for (int c = 0; c < 30; ++c)
      q.add(c * 2.0 + 0.4 * rnd(), r * 2.0 + 0.4 * rnd(), 0.8 + 0.2 * rnd(), 1);
  for (double cn : {3.0, 4.5, 6.0}) {
    const auto g = gap_for_contact_number(q, cn);
    const std::size_t k = static_cast<std::size_t>(std::llround(cn * q.size() / 2));
    EXPECT_EQ(find_bonds(q, g.gap).size(), k) << cn;
    EXPECT_NEAR(g.cn, 2.0 * k / q.size(), 1e-12);
  }
}
