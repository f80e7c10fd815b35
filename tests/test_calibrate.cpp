// Calibration: the case it writes reproduces the targets when solved on its own; targets beyond
// the packing's reach are reported with the limit.
#include <gtest/gtest.h>

#include "drivers/calibrate.hpp"
#include "drivers/run_case.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {
const std::string t20 = test::lattice_case(20) + "ks_ratio = 0.0\n";

// The written case, read back as a user's file would be, and solved from scratch.
StaticRun solve_written(const CalibrationResult& r) {
  return run_static_case(parse_case(to_toml(r.calibrated, "calibrated"), "calibrated.toml"), "");
}
} // namespace

// Parameter: the Poisson's ratio aimed at.
class RoundTrip : public testing::TestWithParam<double> {};

TEST_P(RoundTrip, ReproducesThePlaneStressTargets) {
  const double nu = GetParam();
  CalibrationTarget t;
  t.E = 5e9;
  t.nu = nu;
  const CalibrationResult r = calibrate(parse_case(t20, "t20.toml"), t);
  ASSERT_TRUE(r.reached) << r.message;
  EXPECT_LE(r.solves, 8) << "nu = " << nu;
  const StaticRun run = solve_written(r);
  EXPECT_NEAR(run.measures.nu, nu, 1e-3);
  EXPECT_NEAR(run.measures.E / 5e9, 1.0, 1e-3);
  // The affine start is close on the lattice: nu(r) = (1 - r)/(3 + r) within a few %.
  EXPECT_NEAR(r.calibrated.bonds.ks_ratio, r.affine_ks_ratio, 0.05 + 0.1 * r.affine_ks_ratio);
}

INSTANTIATE_TEST_SUITE_P(Calibrate, RoundTrip, testing::Values(0.3, 0.2, 0.0, -0.2),
                         [](const auto& i) {
                           return test::param_name({{"nu", i.param}});
                         });

TEST(Calibrate, PlaneStrainTargetsAndOtherReadings) {
  CalibrationTarget t;
  t.E = 3e9;
  t.nu = 0.15;
  t.plane_strain = true;
  const CalibrationResult r = calibrate(parse_case(t20, "t20.toml"), t);
  ASSERT_TRUE(r.reached) << r.message;
  const StaticRun run = solve_written(r);
  EXPECT_NEAR(run.measures.nu_plane_strain, 0.15, 1e-3);
  EXPECT_NEAR(run.measures.E_plane_strain / 3e9, 1.0, 1e-3);

  t = CalibrationTarget{};
  t.E = 4e9;
  t.nu = 0.25;
  t.modulus = "internal";
  t.poisson = "fit";
  const CalibrationResult f = calibrate(parse_case(t20, "t20.toml"), t);
  ASSERT_TRUE(f.reached) << f.message;
  const StaticRun fr = solve_written(f);
  EXPECT_NEAR(fr.measures.nu_fit, 0.25, 1e-3);
  EXPECT_NEAR(fr.measures.E_internal / 4e9, 1.0, 1e-3);
}

TEST(Calibrate, FixedWallsCapTheEq30ModulusButAreCalibratedUpToIt) {
  const CaseConfig c = parse_case(t20 + "[walls]\nkn = 1e9\n", "t20w.toml");
  CalibrationTarget t;
  t.E = 5e9;
  t.nu = 0.2;
  const CalibrationResult r = calibrate(c, t);
  ASSERT_TRUE(r.reached) << r.message;
  const StaticRun run = solve_written(r);
  EXPECT_NEAR(run.measures.E / 5e9, 1.0, 1e-3);
  EXPECT_NEAR(run.measures.nu, 0.2, 1e-3);
  t.E = 2e10; // above what the 1e9 N/m wall springs in series allow
  const CalibrationResult capped = calibrate(c, t);
  EXPECT_FALSE(capped.reached);
  EXPECT_NE(capped.message.find("wall springs"), std::string::npos) << capped.message;
  EXPECT_NE(capped.message.find("cap it at about 8.5"), std::string::npos) << capped.message;
}

TEST(Calibrate, UnreachablePoissonRatiosSayHowFarThePackingGoes) {
  CalibrationTarget t;
  t.E = 1e9;
  t.nu = 0.6; // the lattice gives at most ~0.35 (ks = 0) and cannot be thinned
  const CalibrationResult r = calibrate(parse_case(t20, "t20.toml"), t);
  EXPECT_FALSE(r.reached);
  EXPECT_NE(r.message.find("unreachable"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("largest reached is nu = 0.35"), std::string::npos) << r.message;
  t.nu = -0.9;
  const CalibrationResult low = calibrate(parse_case(t20, "t20.toml"), t);
  EXPECT_FALSE(low.reached);
  EXPECT_NE(low.message.find("ks/kn = 10"), std::string::npos) << low.message;
}

TEST(Calibrate, LowersTheContactNumberWhenShearStiffnessCannotRaiseNu) {
  // A random packing at CN 6 stays near nu = 1/3 at ks = 0; 0.5 needs a sparser network.
  const CaseConfig c = parse_case("[packing]\ntype = \"random\"\nwidth = 500.0\nheight = 500.0\n"
                                  "[bonds]\ntarget_cn = 6.0\nks_ratio = 0.2\n",
                                  "r.toml");
  CalibrationTarget t;
  t.E = 5e8;
  t.nu = 0.5;
  t.poisson = "fit";
  const CalibrationResult r = calibrate(c, t);
  ASSERT_TRUE(r.reached) << r.message;
  ASSERT_TRUE(r.calibrated.bonds.target_cn);
  EXPECT_LT(*r.calibrated.bonds.target_cn, 6.0);
  const StaticRun run = solve_written(r);
  EXPECT_NEAR(run.measures.nu_fit, 0.5, 1e-3);
  EXPECT_NEAR(run.measures.E / 5e8, 1.0, 1e-3);
}

TEST(Calibrate, TargetsNoMaterialHasAreCaseErrors) {
  const CaseConfig c = parse_case(t20, "t20.toml");
  CalibrationTarget t;
  t.E = 1e9;
  t.nu = 1.0;
  EXPECT_THROW(calibrate(c, t), CaseError);
  t.nu = 0.5;
  t.plane_strain = true;
  EXPECT_THROW(calibrate(c, t), CaseError);
  t.plane_strain = false;
  t.E = -1;
  EXPECT_THROW(calibrate(c, t), CaseError);
}

// Parameter: a case text.
class WrittenCases : public testing::TestWithParam<const char*> {};

TEST_P(WrittenCases, ReadBackEqual) {
  const char* text = GetParam();
  const CaseConfig a = parse_case(text, "a.toml");
  const CaseConfig b = parse_case(to_toml(a, "two lines\nof comment"), "b.toml");
  EXPECT_TRUE(a.packing == b.packing) << to_toml(a);
  EXPECT_TRUE(a.bonds == b.bonds) << to_toml(a);
  EXPECT_TRUE(a.walls == b.walls);
  EXPECT_TRUE(a.test == b.test);
  EXPECT_TRUE(a.solver == b.solver);
  EXPECT_TRUE(a.explicit_ == b.explicit_);
}

INSTANTIATE_TEST_SUITE_P(
    CaseFile, WrittenCases,
    testing::Values(
        "[packing]\ntype = \"triangle\"\nN = 7\nrows = 5\ndiameter = 2.5\n[bonds]\ngap = 0.03\n"
        "kn = 3.3e8\nks_ratio = 0.1\ndwr = 0.4\nshear_lever = \"radius\"\n[walls]\nkn = 2e9\n",
        "[packing]\ntype = \"random\"\nwidth = 300.0\nheight = 200.0\nseed = 9\n[bonds]\n"
        "target_cn = 4.75\nrattlers = \"error\"\nfloppy = \"remove\"\n[explicit]\ndt = 1e-3\n"
        "max_steps = 77\n[test]\ndisplacement = 0.02\nvelocity = 0.5\n"),
    [](const auto& i) { return i.index == 0 ? "triangle" : "random"; });
