// The 3D affine (hyper-elastic) theory of Sec. 2.2 (reference/HyperElastic3d), checked against
// hand derivations: the Cubic-II lattice's bonds (the DLSM's packing: 6 face neighbours at d and
// 12 edge diagonals at sqrt(2) d, one kn and one ks) give Eq. 20 exactly with
// alpha^3D = sum l^2 / V = 15 / d (per particle: 3 face bonds, d^2 each, and 6 edge bonds, 2 d^2
// each, in a volume d^3), hence Eq. 21-23; the simple cubic lattice (face bonds only) is not
// isotropic, with its moduli by hand.
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reference/HyperElastic.hpp"
#include "reference/HyperElastic3d.hpp"
#include "tests/param_name.hpp"

namespace bdem {
namespace {

using Bonds3 = std::vector<std::array<double, 3>>;

// Each bond of one particle's share of the Cubic-II lattice, once.
Bonds3 cubic_ii(double d) {
  Bonds3 b = {{d, 0, 0}, {0, d, 0}, {0, 0, d}};
  for (double s : {1.0, -1.0}) {
    b.push_back({d, s * d, 0});
    b.push_back({d, 0, s * d});
    b.push_back({0, d, s * d});
  }
  return b;
}

// Eq. 20 with its second diagonal entry 3 kn + 2 ks (the paper prints 3 kn + ks; the isotropy
// it assumes makes the three equal).
Matrix6d eq20(double alpha, double kn, double ks) {
  Matrix6d C = Matrix6d::Zero();
  for (int r = 0; r < 3; ++r) {
    for (int s = 0; s < 3; ++s)
      C(r, s) = r == s ? 3 * kn + 2 * ks : kn - ks;
    C(r + 3, r + 3) = kn + 1.5 * ks;
  }
  return alpha / 15 * C;
}

class CubicII : public ::testing::TestWithParam<double> {};

TEST_P(CubicII, GivesEquation20WithAlpha15OverD) {
  const double d = 20, kn = 1e9, r = GetParam(), ks = r * kn;
  const AffineElasticity3d a = affine_elasticity_3d(cubic_ii(d), kn, ks, d * d * d);
  EXPECT_NEAR(a.alpha, 15 / d, 1e-15);
  const Matrix6d want = eq20(15 / d, kn, ks);
  EXPECT_LE((a.C - want).norm(), 1e-13 * want.norm()) << a.C;
  EXPECT_LE(a.anisotropy, 1e-14);
  EXPECT_NEAR(a.nu, affine_nu_3d(r), 1e-14);
  EXPECT_NEAR(a.E, affine_E_3d(a.alpha, kn, r), 1e-12 * a.E);
  // Eq. 21-22 give back the springs from the moduli.
  const SpringPair k = springs_for_3d(a.alpha, a.E, a.nu);
  EXPECT_NEAR(k.kn, kn, 1e-9 * kn);
  EXPECT_NEAR(k.ks, ks, 1e-9 * kn);
}

// r = ks/kn: Eq. 23's nu from 0.25 (r = 0) to 0.5 (r = -2/3, where the shear modulus
// alpha (2 kn + 3 ks) / 30 vanishes) and down to 0 (r = 1).
INSTANTIATE_TEST_SUITE_P(Affine3d, CubicII, ::testing::Values(-0.5, -0.2, 0.0, 0.25, 1.0),
                         [](const auto& info) {
                           std::string name = "r";
                           name += test::param_name(info.param);
                           return name;
                         });

TEST(Affine3d, CubicIIIsIsotropicInAnyOrientation) {
  const double d = 1, kn = 2, ks = 0.3;
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  Bonds3 turned;
  for (const auto& b : cubic_ii(d)) {
    const Eigen::Vector3d v = R * Eigen::Vector3d(b[0], b[1], b[2]);
    turned.push_back({v[0], v[1], v[2]});
  }
  const AffineElasticity3d a = affine_elasticity_3d(turned, kn, ks, d * d * d);
  EXPECT_LE((a.C - eq20(15 / d, kn, ks)).norm(), 1e-12 * a.C.norm());
}

// Face bonds only: C11 = kn l^2 / V = kn / d, C12 = 0, and each shear meets the ks of the two
// bonds across it, a quarter each after the averaging: C44 = ks / (2 d). Cubic, not isotropic.
TEST(Affine3d, SimpleCubicByHand) {
  const double d = 2, kn = 3, ks = 1;
  const Bonds3 face = {{d, 0, 0}, {0, d, 0}, {0, 0, d}};
  const AffineElasticity3d a = affine_elasticity_3d(face, kn, ks, d * d * d);
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(a.C(r, r), kn / d, 1e-15);
    EXPECT_NEAR(a.C(r, (r + 1) % 3), 0.0, 1e-15);
    EXPECT_NEAR(a.C(r + 3, r + 3), ks / (2 * d), 1e-15);
  }
  EXPECT_GT(a.anisotropy, 0.2);
  // Its isotropic part is still Eq. 20's (the average over orientations forgets them).
  EXPECT_NEAR(a.nu, affine_nu_3d(ks / kn), 1e-14);
}

// Bonds in random directions approach the isotropic network of Eq. 20 itself, not only in their
// isotropic part.
TEST(Affine3d, RandomDirectionsApproachEquation20) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  Bonds3 b;
  for (int k = 0; k < 200000; ++k) {
    Eigen::Vector3d v(g(rng), g(rng), g(rng));
    v.normalize();
    b.push_back({v[0], v[1], v[2]});
  }
  for (const double r : {-0.3, 0.0, 0.5}) {
    const AffineElasticity3d a = affine_elasticity_3d(b, 1.0, r, 1000.0);
    EXPECT_LE(a.anisotropy, 0.01) << r;
    EXPECT_LE((a.C - eq20(a.alpha, 1.0, r)).norm(), 0.01 * a.C.norm()) << r;
  }
}

TEST(Affine3d, RefusesWhatHasNoAnswer) {
  EXPECT_THROW(affine_elasticity_3d(cubic_ii(1), 1, 0, 0), std::invalid_argument);
  EXPECT_THROW(affine_elasticity_3d({{0, 0, 0}}, 1, 0, 1), std::invalid_argument);
  EXPECT_THROW(springs_for_3d(15, 1e9, 0.5), std::invalid_argument);
  EXPECT_THROW(springs_for_3d(15, -1, 0.2), std::invalid_argument);
}

} // namespace
} // namespace bdem
