// The bond law (Eq. 1-11) and its linearised stiffness K_b = B^T D B.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <utility>

#include "interactions/bonded_disk.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {
struct Pair {
  double xi, yi, ri, xj, yj, rj;
  double l() const { return std::hypot(xj - xi, yj - yi); }
  double gap() const { return l() - ri - rj; }
  BondFrame frame(const BondedDiskLaw& law) const {
    return law.frame((xj - xi) / l(), (yj - yi) / l(), ri, rj, gap());
  }
};

// A gapped, inclined pair of unequal disks: the general case.
const Pair pair{1.0, 2.0, 0.7, 2.3, 3.1, 0.5};

BondLawParams params(ShearLever lever = ShearLever::MidGap) {
  BondLawParams p;
  p.kn = 3e8;
  p.ks = 0.4 * p.kn;
  p.dwr = 0.6;
  p.lever = lever;
  return p;
}

// Displacement of both particles under a rigid motion: translation (tx, ty) plus rotation w
// about the point (cx, cy).
Vector6 rigid(const Pair& p, double tx, double ty, double w, double cx, double cy) {
  Vector6 q;
  q << tx - w * (p.yi - cy), ty + w * (p.xi - cx), w, tx - w * (p.yj - cy), ty + w * (p.xj - cx), w;
  return q;
}
} // namespace

TEST(BondLaw, StiffnessIsSymmetricPsdOfRankThree) {
  const BondedDiskLaw law(params());
  const Matrix6 K = law.stiffness(pair.frame(law));
  EXPECT_LT((K - K.transpose()).norm(), 1e-12 * K.norm());
  Eigen::SelfAdjointEigenSolver<Matrix6> es(K);
  const auto ev = es.eigenvalues();
  const double top = ev.maxCoeff();
  int positive = 0;
  for (int k = 0; k < 6; ++k) {
    EXPECT_GT(ev[k], -1e-10 * top);
    if (ev[k] > 1e-10 * top) ++positive;
  }
  EXPECT_EQ(positive, 3);
}

TEST(BondLaw, RankDropsWhenShearOrBendingVanish) {
  BondLawParams p = params();
  p.ks = 0;
  p.dwr = 0;
  const BondedDiskLaw law(p);
  Eigen::SelfAdjointEigenSolver<Matrix6> es(law.stiffness(pair.frame(law)));
  int positive = 0;
  for (int k = 0; k < 6; ++k)
    positive += es.eigenvalues()[k] > 1e-10 * es.eigenvalues().maxCoeff();
  EXPECT_EQ(positive, 1);
}

TEST(BondLaw, RigidMotionsGiveNoForceWithMidGapLeverArms) {
  const BondedDiskLaw law(params());
  const BondFrame f = pair.frame(law);
  const Matrix6 K = law.stiffness(f);
  for (const Vector6& q :
       {rigid(pair, 1, 0, 0, 0, 0), rigid(pair, 0, 1, 0, 0, 0), rigid(pair, 0, 0, 1, 0, 0),
        rigid(pair, 0, 0, 1, 5, -3), rigid(pair, 0.3, -0.2, 0.7, pair.xi, pair.yi)}) {
    const BondStrain s = BondedDiskLaw::strain(f, q.data(), q.data() + 3);
    EXPECT_NEAR(s.normal, 0, 1e-12);
    EXPECT_NEAR(s.shear, 0, 1e-12);
    EXPECT_NEAR(s.rotation, 0, 1e-12);
    EXPECT_LT((K * q).norm(), 1e-6 * K.norm() * q.norm());
  }
}

TEST(BondLaw, LiteralRadiusArmsGiveShearOfGapTimesRotation) {
  const BondedDiskLaw law(params(ShearLever::Radius));
  const BondFrame f = pair.frame(law);
  const double w = 1e-3;
  const Vector6 q = rigid(pair, 0.1, 0.2, w, -1, 4);
  const BondStrain s = BondedDiskLaw::strain(f, q.data(), q.data() + 3);
  EXPECT_NEAR(s.normal, 0, 1e-14);
  EXPECT_NEAR(s.shear, pair.gap() * w, 1e-14);
  // Translations alone still give nothing.
  const Vector6 t = rigid(pair, 0.1, 0.2, 0, 0, 0);
  EXPECT_NEAR(BondedDiskLaw::strain(f, t.data(), t.data() + 3).shear, 0, 1e-14);
}

TEST(BondLaw, UnitRelativeRotationCarriesTheBendingMoment) {
  const BondedDiskLaw law(params());
  const BondFrame f = pair.frame(law);
  const double db = 0.6 * std::min(pair.ri, pair.rj); // Eq. 1
  EXPECT_DOUBLE_EQ(f.db, db);
  const BondForce F = law.force(f, BondStrain{0, 0, 1});
  EXPECT_NEAR(F.moment, 3e8 * db * db / 4, 1e-6); // Eq. 4 integrated
  EXPECT_NEAR(F.normal, 0, 0);
  double plus, minus;
  BondedDiskLaw::sub_spring_forces(f, F, plus, minus); // Eq. 3: +- kn db / 4 per unit rotation
  EXPECT_NEAR(plus, 3e8 * db / 4, 1e-6);
  EXPECT_NEAR(minus, -3e8 * db / 4, 1e-6);
}

TEST(BondLaw, StiffnessTimesDisplacementEqualsInternalForces) {
  const BondedDiskLaw law(params());
  const BondFrame f = pair.frame(law);
  Vector6 q;
  q << 0.01, -0.02, 0.003, -0.005, 0.04, -0.001;
  const BondForce F = law.force(f, BondedDiskLaw::strain(f, q.data(), q.data() + 3));
  Vector6 g;
  BondedDiskLaw::internal_forces(f, F, g.data(), g.data() + 3);
  EXPECT_LT((law.stiffness(f) * q - g).norm(), 1e-9 * g.norm());
  // Newton's third law for the translational part; moment balance about the origin.
  EXPECT_NEAR(g[0] + g[3], 0, 1e-6);
  EXPECT_NEAR(g[1] + g[4], 0, 1e-6);
  const double moment =
      g[2] + g[5] + (pair.xi * g[1] - pair.yi * g[0]) + (pair.xj * g[4] - pair.yj * g[3]);
  EXPECT_NEAR(moment, 0, 1e-9 * g.norm());
}

TEST(BondLaw, InternalForcesAreTheTransposeOfTheStrain) {
  // internal_forces (B^T F) and strain (B q) are written apart: each must be the other's adjoint,
  // F . (B q) = (B^T F) . q for every F and q, for either lever.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  for (ShearLever lever : {ShearLever::MidGap, ShearLever::Radius}) {
    const BondedDiskLaw law(params(lever));
    const BondFrame f = pair.frame(law);
    const auto B = BondedDiskLaw::kinematics(f);
    for (int trial = 0; trial < 20; ++trial) {
      Vector6 q, g;
      for (auto& v : q)
        v = U(rng);
      const BondForce F{U(rng), U(rng), U(rng)};
      BondedDiskLaw::internal_forces(f, F, g.data(), g.data() + 3);
      const Eigen::Vector3d Fv(F.normal, F.shear, F.moment);
      EXPECT_LT((B.transpose() * Fv - g).norm(), 1e-15 * (1 + g.norm()));
      const BondStrain s = BondedDiskLaw::strain(f, q.data(), q.data() + 3);
      EXPECT_LT((B * q - Eigen::Vector3d(s.normal, s.shear, s.rotation)).norm(), 1e-15);
    }
  }
}

// ks/kn and dwr: both springs, no shear, no bending.
class LawEnergy : public testing::TestWithParam<std::pair<double, double>> {};

TEST_P(LawEnergy, IsHalfTheWorkOfTheStiffness) {
  // F . D^-1 F / 2 = q^T K q / 2, and with ks = 0 or dWR = 0 the spring without stiffness holds
  // nothing (no division by zero).
  const auto [ks, dwr] = GetParam();
  BondLawParams p = params();
  p.ks = ks * p.kn;
  p.dwr = dwr;
  const BondedDiskLaw law(p);
  const BondFrame f = pair.frame(law);
  Vector6 q;
  q << 0.01, -0.02, 0.003, -0.005, 0.04, -0.001;
  const BondForce F = law.force(f, BondedDiskLaw::strain(f, q.data(), q.data() + 3));
  const double want = 0.5 * q.dot(law.stiffness(f) * q);
  EXPECT_NEAR(law.energy(f, F), want, 1e-12 * want);
  const BondEnergy e = law.energy_parts(f, F);
  EXPECT_NEAR(e.normal, 0.5 * F.normal * F.normal / p.kn, 1e-12 * want);
  EXPECT_EQ(e.shear == 0, ks == 0);
  EXPECT_EQ(e.bending == 0, dwr == 0);
}

INSTANTIATE_TEST_SUITE_P(BondLaw, LawEnergy,
                         testing::Values(std::pair{0.4, 0.6}, std::pair{0.0, 0.6},
                                         std::pair{0.4, 0.0}),
                         [](const auto& i) {
                           return test::param_name({{"r", i.param.first}, {"dwr", i.param.second}});
                         });
