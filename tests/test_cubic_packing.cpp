// The 3D cubic packing (the paper's Cubic-II, model/CubicPacking): its spheres and bonds against a
// brute-force search and the closed-form count, and its affine (hyper-elastic) tensor: Eq. 17
// summed over the bonds of one lattice site is Eq. 20's isotropic tensor with alpha = 15 / d,
// whose Young's modulus and Poisson's ratio are Eq. 21-23's.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "model/CubicPacking.hpp"

using namespace bdem;

namespace {
CubicPacking block(int nx, int ny, int nz) {
  CubicPacking c;
  c.nx = nx, c.ny = ny, c.nz = nz;
  return c;
}
} // namespace

TEST(CubicPacking, SpheresSitOnTheLatticeWithTheirMass) {
  const CubicPacking c = block(4, 3, 5);
  const Particles p = c.build();
  ASSERT_EQ(p.size(), 60u);
  ASSERT_TRUE(p.is_3d());
  ASSERT_EQ(p.z.size(), p.size());
  const double d = c.diameter, R = d / 2;
  for (int iz = 0; iz < 5; ++iz)
    for (int iy = 0; iy < 3; ++iy)
      for (int ix = 0; ix < 4; ++ix) {
        const std::size_t k = c.id(ix, iy, iz);
        EXPECT_EQ(p.x[k], (ix + 0.5) * d);
        EXPECT_EQ(p.y[k], (iy + 0.5) * d);
        EXPECT_EQ(p.z[k], (iz + 0.5) * d);
        EXPECT_EQ(p.radius[k], R);
        EXPECT_NEAR(p.mass[k], c.density * 4.0 / 3.0 * std::numbers::pi * R * R * R, 1e-9);
        EXPECT_NEAR(p.inertia[k], 0.4 * p.mass[k] * R * R, 1e-9 * p.inertia[k]);
      }
  // 2D and 3D particles do not mix.
  Particles disks;
  disks.add(0, 0, 1, 1);
  EXPECT_THROW(disks.add_sphere(0, 0, 0, 1, 1), std::logic_error);
  Particles spheres = p;
  EXPECT_THROW(spheres.add(0, 0, 1, 1), std::logic_error);
  EXPECT_THROW(block(0, 2, 2).build(), std::invalid_argument);
}

// Every pair at a face (d) or edge-diagonal (sqrt 2 d) distance is a bond, no other: against an
// O(n^2) search; sorted, with unit normals from i to j, lengths and gaps.
TEST(CubicPacking, BondsAreTheFaceAndEdgeNeighboursByBruteForce) {
  const CubicPacking c = block(4, 3, 5);
  const Particles p = c.build();
  const Bonds b = c.bonds();
  const double d = c.diameter;
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
      const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (l > std::sqrt(2.0) * d * (1 + 1e-9)) continue;
      ASSERT_LT(k, b.size());
      EXPECT_EQ(b.i[k], static_cast<std::int32_t>(i));
      EXPECT_EQ(b.j[k], static_cast<std::int32_t>(j));
      EXPECT_NEAR(b.length[k], l, 1e-12 * d);
      EXPECT_NEAR(b.gap[k], l - d, 1e-12 * d);
      EXPECT_NEAR(b.nx[k], dx / l, 1e-14);
      EXPECT_NEAR(b.ny[k], dy / l, 1e-14);
      EXPECT_NEAR(b.nz[k], dz / l, 1e-14);
      ++k;
    }
  EXPECT_EQ(k, b.size());
  EXPECT_EQ(b.size(), c.bond_count());
  // 4 x 3 x 5: faces 3*3*5 + 4*2*5 + 4*3*4 = 133, diagonals 2 (3*2*5 + 4*2*4 + 3*3*4) = 196.
  EXPECT_EQ(c.bond_count(), 329u);
  // A cube of n per side: 3 n^2 (n - 1) faces and 6 n (n - 1)^2 diagonals.
  for (int n : {1, 2, 5})
    EXPECT_EQ(block(n, n, n).bond_count(),
              static_cast<std::size_t>(3 * n * n * (n - 1) + 6 * n * (n - 1) * (n - 1)));
  EXPECT_EQ(block(5, 5, 5).bonds().size(), block(5, 5, 5).bond_count());
  // Degrees: 18 inside, 6 at a corner (3 faces, 3 diagonals), 9 on an edge, 13 on a face.
  const std::vector<int> deg = bond_degree(p.size(), b);
  EXPECT_EQ(deg[c.id(1, 1, 1)], 18);
  EXPECT_EQ(deg[c.id(0, 0, 0)], 6);
  EXPECT_EQ(deg[c.id(1, 0, 0)], 9);
  EXPECT_EQ(deg[c.id(1, 1, 0)], 13);
}

// Eq. 17 summed over the bonds of one site of the infinite lattice (its 18 bonds, each shared
// with the neighbour at its other end, so weighted 1/2), per site volume d^3, in the matrix form
// of Eq. 19, is Eq. 20 with alpha = sum l^2 / V = (3 d^2 + 6 (sqrt 2 d)^2) / d^3 = 15 / d. (Eq. 20
// as printed has 3 kn + ks in its second diagonal entry; isotropy, and this sum, give
// 3 kn + 2 ks there as in the first and third.) Its compliance gives Eq. 21-23: E = alpha kn
// (2 + 3 r) / (3 (4 + r)) and nu = (1 - r) / (4 + r), r = ks / kn, for r > -2/3 (below that the
// tensor is not positive definite).
TEST(CubicPacking, Eq17OverASiteIsEq20WithAlphaFifteenOverD) {
  const CubicPacking c = block(3, 3, 3);
  const Bonds b = c.bonds();
  const std::int32_t centre = static_cast<std::int32_t>(c.id(1, 1, 1));
  const double d = c.diameter, V = d * d * d;
  double alpha = 0;
  for (std::size_t k = 0; k < b.size(); ++k)
    if (b.i[k] == centre || b.j[k] == centre) alpha += 0.5 * b.length[k] * b.length[k] / V;
  EXPECT_NEAR(alpha, 15 / d, 1e-14 * alpha);
  EXPECT_DOUBLE_EQ(c.alpha(), 15 / d);
  const int pair[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {0, 2}}; // Eq. 19's order
  for (const double r : {0.5, 0.2, 0.0, -0.3}) {
    const double kn = 1e9, ks = r * kn;
    double C[3][3][3][3] = {};
    for (std::size_t k = 0; k < b.size(); ++k) {
      if (b.i[k] != centre && b.j[k] != centre) continue;
      const double xi[3] = {b.nx[k], b.ny[k], b.nz[k]}, l2 = b.length[k] * b.length[k];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          for (int n = 0; n < 3; ++n)
            for (int m = 0; m < 3; ++m) {
              const double x4 = xi[i] * xi[j] * xi[n] * xi[m];
              C[i][j][n][m] += 0.5 * l2 * (kn * x4 + ks * ((i == n) * xi[j] * xi[m] - x4)) / V;
            }
    }
    Eigen::Matrix<double, 6, 6> omega, eq20;
    for (int I = 0; I < 6; ++I)
      for (int J = 0; J < 6; ++J) {
        const int i = pair[I][0], j = pair[I][1], n = pair[J][0], m = pair[J][1];
        omega(I, J) = 0.5 * (C[i][j][n][m] + C[i][j][m][n]);
      }
    eq20.setZero();
    for (int I = 0; I < 3; ++I) {
      for (int J = 0; J < 3; ++J)
        eq20(I, J) = I == J ? 3 * kn + 2 * ks : kn - ks;
      eq20(I + 3, I + 3) = kn + 1.5 * ks;
    }
    eq20 *= alpha / 15;
    EXPECT_LT((omega - eq20).cwiseAbs().maxCoeff(), 1e-12 * eq20.cwiseAbs().maxCoeff())
        << "r " << r << "\n"
        << omega << "\n\n"
        << eq20;
    const Eigen::Matrix3d S = omega.topLeftCorner<3, 3>().inverse();
    EXPECT_NEAR(-S(0, 1) / S(0, 0), (1 - r) / (4 + r), 1e-12) << "r " << r; // Eq. 23
    const double E = 1 / S(0, 0);
    EXPECT_NEAR(E, alpha * kn * (2 + 3 * r) / (3 * (4 + r)), 1e-12 * E) << "r " << r;
    const double nu = (1 - r) / (4 + r);
    EXPECT_NEAR(kn, 3 * E / (alpha * (1 - 2 * nu)), 1e-9 * kn);                           // Eq. 21
    EXPECT_NEAR(ks, 3 * (1 - 4 * nu) * E / (alpha * (1 + nu) * (1 - 2 * nu)), 1e-9 * kn); // Eq. 22
  }
}

// Eq. 12 among spheres (find_bonds on x, y, z): the lattice's centres with a dGap between the
// edge diagonal's (sqrt 2 - 1) d and the body diagonal's (sqrt 3 - 1) d give the lattice's own
// bonds, the same pairs in the same order, their normals and lengths to rounding.
TEST(CubicPacking, FindBondsAmongSpheresGivesTheLatticesBonds) {
  const CubicPacking c{5, 4, 3, 20};
  const Particles p = c.build();
  const Bonds own = c.bonds();
  for (const double gap : {0.45 * 20, 0.7 * 20}) {
    const Bonds found = find_bonds(p, gap);
    ASSERT_EQ(found.size(), own.size()) << gap;
    ASSERT_EQ(found.nz.size(), own.size());
    for (std::size_t k = 0; k < own.size(); ++k) {
      ASSERT_EQ(found.i[k], own.i[k]) << k;
      ASSERT_EQ(found.j[k], own.j[k]) << k;
      EXPECT_NEAR(found.nx[k], own.nx[k], 1e-15) << k;
      EXPECT_NEAR(found.ny[k], own.ny[k], 1e-15) << k;
      EXPECT_NEAR(found.nz[k], own.nz[k], 1e-15) << k;
      EXPECT_NEAR(found.length[k], own.length[k], 1e-13) << k;
    }
  }
  // Below the edge diagonal only the face bonds; above the body diagonal more.
  EXPECT_EQ(find_bonds(p, 0.4 * 20).size(),
            static_cast<std::size_t>(4 * 4 * 3 + 5 * 3 * 3 + 5 * 4 * 2));
  EXPECT_GT(find_bonds(p, 0.75 * 20).size(), own.size());
}
