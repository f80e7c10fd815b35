// The explicit damped solver against the static solve of the same model (issue acceptance).
#include <gtest/gtest.h>

#include "drivers/run_explicit.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {
Crosscheck crosscheck(double r, double dwr, double gap) {
  // T20, U = 0.01 m: U/H = 2.9e-5.
  const CaseConfig c =
      parse_case(test::lattice_case(20), "crosscheck.toml",
                 {"bonds.ks_ratio=" + std::to_string(r), "bonds.dwr=" + std::to_string(dwr),
                  "bonds.gap=" + std::to_string(gap), "test.displacement=0.01"});
  return run_crosscheck(c, {});
}

void expect_agreement(const Crosscheck& x, const std::string& what) {
  EXPECT_TRUE(x.explicit_run.converged) << what;
  EXPECT_NEAR(x.explicit_run.measures.nu, x.static_run.measures.nu, 0.002) << what;
  EXPECT_NEAR(x.explicit_run.measures.E / x.static_run.measures.E, 1, 0.005) << what;
  EXPECT_LE(x.u_rel_l2, 0.01) << what;
  EXPECT_TRUE(x.agrees) << what;
}
} // namespace

// ks/kn = r and dwr.
class T20NearestNeighbours : public testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(T20NearestNeighbours, Agree) {
  const auto [r, dwr] = GetParam();
  expect_agreement(crosscheck(r, dwr, 0.2),
                   "r " + std::to_string(r) + " dwr " + std::to_string(dwr));
}

INSTANTIATE_TEST_SUITE_P(
    Crosscheck, T20NearestNeighbours,
    testing::Combine(testing::Values(0.0, 0.2), testing::Values(0.0, 0.5)), [](const auto& i) {
      return test::param_name({{"r", std::get<0>(i.param)}, {"dwr", std::get<1>(i.param)}});
    });

TEST(Crosscheck, T20LongRangeBonds) {
  expect_agreement(crosscheck(0.2, 0.0, 20.2), "dGap 1.01 d");
}

// The central-force lattice (bonds.law = "central": points with ux, uy, normal springs only), its
// static answer against its own explicit run: nearest neighbours and long-range bonds.
class CentralLaw : public testing::TestWithParam<double> {};

TEST_P(CentralLaw, StaticAndExplicitAgree) {
  const double gap = GetParam();
  const CaseConfig c = parse_case(test::lattice_case(20), "central.toml",
                                  {"bonds.law=central", "bonds.ks_ratio=0", "bonds.dwr=0",
                                   "bonds.gap=" + std::to_string(gap), "test.displacement=0.01"});
  const Crosscheck x = run_crosscheck(c, {});
  // Points: two DOFs each, in both answers.
  ASSERT_EQ(x.explicit_run.u.size(), 2 * x.explicit_run.model.particles.size());
  ASSERT_EQ(x.static_run.result.u.size(), x.explicit_run.u.size());
  expect_agreement(x, "central, dGap " + std::to_string(gap));
}

INSTANTIATE_TEST_SUITE_P(Crosscheck, CentralLaw, testing::Values(0.2, 20.2), [](const auto& i) {
  return test::param_name({{"gap", i.param}});
});

TEST(Crosscheck, StepCapIsReportedNotHidden) {
  const CaseConfig c = parse_case("[packing]\nN = 10\n", "cap.toml", {"explicit.max_steps=50"});
  const Crosscheck x = run_crosscheck(c, {});
  EXPECT_FALSE(x.explicit_run.converged);
  EXPECT_FALSE(x.agrees);
  EXPECT_EQ(x.explicit_run.summary["stopped_by"], "max_steps");
}
