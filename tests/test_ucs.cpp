// The UCS test of Sec. 3.1.1 against the hyper-elastic closed forms (Sec. 2.2, 2D form of Eq. 17)
// and the paper's observations on the triangle packing.
#include <gtest/gtest.h>

#include "drivers/run_case.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {
StaticRun ucs(int N, double r, double dwr, double gap_over_d = 0.01) {
  CaseConfig c =
      parse_case(test::lattice_case(N), "ucs_test.toml",
                 {"bonds.ks_ratio=" + std::to_string(r), "bonds.dwr=" + std::to_string(dwr),
                  "bonds.gap=" + std::to_string(gap_over_d * 20), "test.displacement=0.01"});
  return run_static_case(c, "");
}

double alpha(const StaticRun& run) { // sum of l^2 over the specimen area
  double s = 0;
  for (double l : run.model.bonds.length)
    s += l * l;
  return s / (run.summary["width"].get<double>() * run.summary["height"].get<double>());
}
} // namespace

// Parameter: ks/kn.
class T100 : public testing::TestWithParam<double> {};

TEST_P(T100, MatchesTheAffineClosedForms) {
  const double r = GetParam();
  const StaticRun run = ucs(100, r, 0.0);
  const double nu_affine = (1 - r) / (3 + r);
  const double E_affine = alpha(run) * 1e9 * (1 + r) / (3 + r);
  EXPECT_NEAR(run.measures.nu, nu_affine, 0.006) << "r = " << r;
  EXPECT_NEAR(run.measures.E_internal / E_affine, 1.0, 0.02) << "r = " << r;
  // Eq. 30 also counts the wall springs' compliance, so it reads lower.
  EXPECT_LT(run.measures.E, run.measures.E_internal) << "r = " << r;
  EXPECT_LT(run.result.residual, 1e-10);
  // Eq. 31-32 are applied to the Eq. 29-30 readings.
  const double nu = run.measures.nu, E = run.measures.E;
  EXPECT_DOUBLE_EQ(run.measures.nu_plane_strain, nu / (1 + nu));
  EXPECT_DOUBLE_EQ(run.measures.E_plane_strain, E * (1 + 2 * nu) / ((1 + nu) * (1 + nu)));
}

INSTANTIATE_TEST_SUITE_P(Ucs, T100, testing::Values(0.0, 0.2, 0.5, 1.0), [](const auto& i) {
  return test::param_name({{"r", i.param}});
});

TEST(Ucs, T20PoissonRatioFallsStrictlyWithShearStiffness) {
  double last = 1.0;
  for (double r : {0.0, 0.2, 0.5, 1.0}) {
    const double nu = ucs(20, r, 0.0).measures.nu;
    EXPECT_LT(nu, last) << "r = " << r;
    last = nu;
  }
}

// Parameter: ks/kn.
class T20BendingSpacing : public testing::TestWithParam<double> {};

TEST_P(T20BendingSpacing, MakesNoApparentDifference) {
  const double r = GetParam();
  const StaticRun a = ucs(20, r, 0.0), b = ucs(20, r, 0.8);
  EXPECT_LT(std::abs(a.measures.nu - b.measures.nu), 0.002) << "r = " << r;
  EXPECT_LT(std::abs(a.measures.E / b.measures.E - 1), 0.005) << "r = " << r;
}

INSTANTIATE_TEST_SUITE_P(Ucs, T20BendingSpacing, testing::Values(0.0, 0.2), [](const auto& i) {
  return test::param_name({{"r", i.param}});
});

TEST(Ucs, SymmetricSpecimenDeformsSymmetrically) {
  // Packing and load are symmetric about x = W/2, so the solution is too, up to the rigid
  // x-translation the pin fixes: with the pinned particle's mirror image moving by 2c, every
  // mirror pair (p, p') has ux(p) + ux(p') = 2c, uy(p) = uy(p'), theta(p) = -theta(p').
  const StaticRun run = ucs(20, 0.2, 0.5);
  const auto& u = run.result.u;
  const auto& P = run.model.particles;
  const double W = run.summary["width"].get<double>();
  auto mirror = [&](int k) {
    for (int q = 0; q < static_cast<int>(P.size()); ++q)
      if (std::abs(P.x[q] - (W - P.x[k])) < 1e-9 && std::abs(P.y[q] - P.y[k]) < 1e-9) return q;
    return -1;
  };
  const int pin = run.summary["pinned_particle"].get<int>();
  EXPECT_EQ(u[3 * pin], 0.0);
  const double two_c = u[3 * mirror(pin)];
  const double scale = std::abs(u[3 * run.points.B]);
  for (int k = 0; k < static_cast<int>(P.size()); ++k) {
    const int q = mirror(k);
    ASSERT_GE(q, 0);
    EXPECT_NEAR(u[3 * k] + u[3 * q], two_c, 1e-9 * scale);
    EXPECT_NEAR(u[3 * k + 1], u[3 * q + 1], 1e-9 * scale);
    EXPECT_NEAR(u[3 * k + 2], -u[3 * q + 2], 1e-9 * scale / 20);
  }
  EXPECT_GT(u[3 * run.points.B] - u[3 * run.points.A], 0); // compression widens it
}

TEST(Ucs, ForceBalanceOfTheWalls) {
  const StaticRun run = ucs(20, 0.5, 0.5, 1.01);
  const auto& R = run.result.reactions;
  ASSERT_EQ(R.size(), 2u);
  EXPECT_NEAR(R[0].fy + R[1].fy, 0, 1e-9 * std::abs(R[1].fy)); // no gravity: walls balance
  EXPECT_GT(R[1].normal, 0);
  EXPECT_NEAR(R[0].normal, R[1].normal, 1e-9 * R[1].normal);
}

TEST(Ucs, StrainFitRecoversAnAffineFieldExactly) {
  Particles p;
  for (int i = 0; i < 30; ++i) // an irregular cloud: the fit must not need rows
    p.add(37.0 * std::fmod(i * 0.618034, 1.0), 41.0 * std::fmod(i * 0.414214, 1.0), 1.0, 2700);
  std::vector<double> u(3 * p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    u[3 * k] = 0.3 - 2e-3 * p.x[k] + 5e-4 * p.y[k];
    u[3 * k + 1] = -0.1 + 7e-4 * p.x[k] - 3e-3 * p.y[k];
  }
  const StrainFit f = fit_strain(p, u, 1.0);
  EXPECT_EQ(f.particles, 30);
  EXPECT_NEAR(f.exx, -2e-3, 1e-15);
  EXPECT_NEAR(f.exy, 5e-4, 1e-15);
  EXPECT_NEAR(f.eyx, 7e-4, 1e-15);
  EXPECT_NEAR(f.eyy, -3e-3, 1e-15);
  Particles two;
  two.add(0, 0, 1, 2700);
  two.add(1, 1, 1, 2700);
  EXPECT_THROW(fit_strain(two, std::vector<double>(6), 1.0), ModelError);
}

// Parameter: ks/kn.
class T100StrainFit : public testing::TestWithParam<double> {};

TEST_P(T100StrainFit, AgreesWithTheAffineClosedForms) {
  const double r = GetParam();
  const StaticRun run = ucs(100, r, 0.0);
  const double E_affine = alpha(run) * 1e9 * (1 + r) / (3 + r);
  EXPECT_NEAR(run.measures.nu_fit, (1 - r) / (3 + r), 0.006) << "r = " << r;
  EXPECT_NEAR(run.measures.E_fit / E_affine, 1.0, 0.02) << "r = " << r;
  EXPECT_GT(run.measures.fit_particles, 2000); // the middle quarter of 10,000 disks
}

INSTANTIATE_TEST_SUITE_P(Ucs, T100StrainFit, testing::Values(0.0, 0.5), [](const auto& i) {
  return test::param_name({{"r", i.param}});
});
