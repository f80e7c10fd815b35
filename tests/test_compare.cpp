// `bdem compare`: the particle model against the FEM on the punch problems of Sec. 3.1.2 and
// 3.2.2, and the FEM half against an exact solution, so a disagreement is the particle model's.
#include <gtest/gtest.h>

#include "drivers/run_compare.hpp"
#include "drivers/run_punch.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {
CaseConfig shipped(const std::string& name, const std::vector<std::string>& set = {}) {
  return load_case(std::string(BDEM_SOURCE_DIR) + "/cases/" + name, set);
}
} // namespace

// Parameter: fem.plane.
class FemHalf : public testing::TestWithParam<const char*> {};

TEST_P(FemHalf, ReproducesTheExactUniaxialSolution) {
  // A punch as wide as the specimen is the UCS platen: the FEM's force must be E W U / H, and
  // plane strain's E/(1 - nu^2) W U / H, whatever constants the UCS gave.
  const char* plane = GetParam();
  const CaseConfig c = parse_case(
      "[packing]\ntype = \"triangle\"\nN = 20\n[bonds]\ngap = 0.2\nks_ratio = 0.2\n"
      "[test]\ntype = \"punch\"\npunch_width = 1e6\ndisplacement = 0.01\n[fem]\nelement = "
      "\"q8\"\n",
      "uniaxial.toml", {std::string("fem.plane=") + plane});
  const Comparison r = run_compare(c, "");
  const double W = r.summary["dem"]["width"].get<double>();
  const double H = r.summary["dem"]["height"].get<double>();
  const double modulus =
      std::string(plane) == "stress" ? r.fem_E : r.fem_E / (1 - r.fem_nu * r.fem_nu);
  EXPECT_NEAR(r.fem_punch_force / (modulus * W * 0.01 / H), 1.0, 1e-9) << plane;
  // The particle model under a full platen is the UCS itself: Eq. 30 read back.
  if (std::string(plane) == "stress") {
    EXPECT_NEAR(r.dem_punch_force / r.fem_punch_force, 1.0, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Compare, FemHalf, testing::Values("stress", "strain"), [](const auto& i) {
  return test::param_name("plane " + std::string(i.param));
});

TEST(Compare, PunchT100MatchesPlaneStressFem) {
  // Paper Fig. 6 (CN 5.92, ks = 0): uy within 3% on both lines against Q9, on a mesh where
  // halving the element size moves the FEM line values by less than 0.5%.
  const Comparison r = run_compare(shipped("punch_t100.toml"), "");
  ASSERT_EQ(r.lines.size(), 2u);
  for (const auto& l : r.lines) {
    EXPECT_LT(l.rel_l2_uy, 0.03) << l.name;
    EXPECT_LT(l.refinement_uy, 0.005) << l.name;
    EXPECT_LT(l.refinement_ux, 0.005) << l.name;
    EXPECT_GT(l.samples.size(), 100u) << l.name;
  }
  EXPECT_NEAR(r.dem_punch_force / r.fem_punch_force, 1.0, 0.02);
}

TEST(Compare, LongRangeMissIsTheWallSpringsNotTheBonds) {
  // CN 17.62: with one kn spring per wall disk the walls dominate Eq. 30's E and the punch, and
  // uy misses the FEM by over 10% (the paper's finding); stiff walls bring it within 2%.
  const Comparison soft = run_compare(shipped("punch_t100_long_range.toml"), "");
  const Comparison stiff =
      run_compare(shipped("punch_t100_long_range.toml", {"walls.kn=1e12"}), "");
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_GT(soft.lines[k].rel_l2_uy, 0.08) << soft.lines[k].name;
    EXPECT_LT(stiff.lines[k].rel_l2_uy, 0.02) << stiff.lines[k].name;
  }
}

TEST(Compare, RandomPunchMatchesWithinEightPercent) {
  // Paper Fig. 13: the 2000 m random specimen at CN 5, ks/kn = 0.2 (nu ~ 0.29), left and bottom
  // supports; uy within 8% on each line (ux is small and non-affine there: reported only).
  const Comparison r = run_compare(shipped("punch_random.toml"), "");
  EXPECT_NEAR(r.nu, 0.3, 0.05);
  for (const auto& l : r.lines)
    EXPECT_LT(l.rel_l2_uy, 0.08) << l.name;
  EXPECT_EQ(r.rigid_shift_x, 0.0); // the left wall holds x: nothing to remove
}

TEST(Compare, BadSetUpsAreNamed) {
  EXPECT_THROW(run_compare(shipped("ucs_t20.toml"), ""), CaseError);
  try {
    run_compare(shipped("punch_t100.toml", {"compare.lines=[\"y=5000\"]"}), "");
    FAIL() << "a line outside the specimen was accepted";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("y=5000"), std::string::npos) << e.what();
  }
  EXPECT_THROW(shipped("punch_t100.toml", {"compare.lines=[\"z=1\"]"}), CaseError);
  EXPECT_THROW(shipped("punch_t100.toml", {"test.supports=[\"left\"]"}), CaseError);
}
