// The paper's findings on random packings (Sec. 3.2.1, Fig. 8-11), on specimens of 2,500-6,000
// disks: nu from the central strain fit (nu_fit), as docs/sweeps-and-calibration.md explains.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/run_case.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {
// One packing shared by every point (the sweep's cache): 800 m x 800 m, about 2,570 disks.
StaticSession& session() {
  static StaticSession s;
  return s;
}

StaticRun point(double cn, double r, double dwr = 0, double box = 800, long seed = 1) {
  const std::string text = "[packing]\ntype = \"random\"\n[bonds]\nkn = 1e9\nfloppy = \"zero\"\n";
  const CaseConfig c =
      parse_case(text, "random_poisson.toml",
                 {"packing.width=" + std::to_string(box), "packing.height=" + std::to_string(box),
                  "packing.seed=" + std::to_string(seed), "bonds.target_cn=" + std::to_string(cn),
                  "bonds.ks_ratio=" + std::to_string(r), "bonds.dwr=" + std::to_string(dwr)});
  return run_static_case(c, "", &session());
}

double nu_fit(const StaticRun& run) {
  return run.measures.nu_fit;
}

double affine_E(const StaticRun& run, double r) { // alpha kn (1 + r)/(3 + r)
  double l2 = 0;
  for (double l : run.model.bonds.length)
    l2 += l * l;
  const double alpha =
      l2 / (run.summary["width"].get<double>() * run.summary["height"].get<double>());
  return alpha * 1e9 * (1 + r) / (3 + r);
}
} // namespace

TEST(RandomPoisson, CentralForcesNuFallsWithContactNumberTowardOneThird) {
  // ks = 0: from the lowest CN that solves (about 4) to 6, nu falls; from 6 to 10 it stays at or
  // above 1/3 (less a little noise).
  double last = INFINITY;
  bool first = true;
  for (double cn : {4.0, 4.25, 4.5, 5.0, 5.5, 6.0}) {
    const StaticRun run = point(cn, 0.0);
    const double nu = nu_fit(run);
    if (first) {
      EXPECT_GT(nu, 0.5) << "lowest CN " << run.summary["CN"].get<double>();
    }
    first = false;
    EXPECT_LT(nu, last) << "CN " << cn;
    last = nu;
  }
  for (double cn : {6.0, 7.0, 8.0, 10.0})
    EXPECT_GT(nu_fit(point(cn, 0.0)), 1.0 / 3 - 0.02) << "CN " << cn;
}

TEST(RandomPoisson, ShearStiffnessLowersNuAndMakesItNegative) {
  for (double cn : {5.0, 5.5, 6.0}) {
    double last = INFINITY;
    for (double r : {0.0, 0.2, 0.5, 1.0, 2.0}) {
      const StaticRun run = point(cn, r);
      const double nu = nu_fit(run);
      EXPECT_LT(nu, last) << "CN " << cn << ", ks/kn " << r;
      last = nu;
      // E by Eq. 30 never exceeds the affine (uniform strain) estimate: relaxation only softens.
      EXPECT_LE(run.measures.E, 1.01 * affine_E(run, r)) << "CN " << cn << ", ks/kn " << r;
    }
    if (cn >= 5.5) {
      EXPECT_LT(last, 0.0) << "CN " << cn << " at ks/kn = 2";
    }
  }
}

// Parameter: the contact number.
class BendingSpacing : public testing::TestWithParam<double> {};

TEST_P(BendingSpacing, MattersOnlySlightly) {
  const double cn = GetParam();
  const double a = nu_fit(point(cn, 0.2, 0.0)), b = nu_fit(point(cn, 0.2, 0.8));
  EXPECT_LT(std::abs(a - b), 0.03) << "CN " << cn << ": " << a << " vs " << b;
}

INSTANTIATE_TEST_SUITE_P(RandomPoisson, BendingSpacing, testing::Values(5.0, 6.0),
                         [](const auto& i) {
                           return test::param_name({{"cn", i.param}});
                         });

TEST(RandomPoisson, TwoSeedsAgreeOnASixThousandDiskSpecimen) {
  const StaticRun a = point(5.0, 0.2, 0.0, 1230, 1), b = point(5.0, 0.2, 0.0, 1230, 2);
  EXPECT_GT(a.model.particles.size(), 5500u);
  EXPECT_LT(std::abs(nu_fit(a) - nu_fit(b)), 0.02) << nu_fit(a) << " vs " << nu_fit(b);
}
