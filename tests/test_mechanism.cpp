// Singular systems are diagnosed with the particles involved, never solved into garbage.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/UcsTest.hpp"
#include "solvers/CholmodSolver.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {
std::string solve_message(const Model& m, const DofMap& dofs) {
  CholmodSolver s;
  try {
    solve_static(m, dofs, s);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}
} // namespace

// ks/kn = r and dwr: with and without shear, with and without bending sub-springs.
class WellPosedUcs : public testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(WellPosedUcs, SolvesForEveryStiffnessCombination) {
  const auto [r, dwr] = GetParam();
  const Model m = test::t10_ucs_model(r, dwr);
  const UcsTest ucs = test::t10_ucs();
  CholmodSolver s;
  const StaticResult res = solve_static(m, ucs.dofs(m), s);
  EXPECT_LT(res.residual, 1e-10) << r << " " << dwr;
  EXPECT_LT(res.force_residual, 1e-9) << r << " " << dwr;
}

INSTANTIATE_TEST_SUITE_P(
    Mechanism, WellPosedUcs, testing::Combine(testing::Values(0.0, 0.3), testing::Values(0.0, 0.5)),
    [](const auto& i) {
      return test::param_name({{"r", std::get<0>(i.param)}, {"dwr", std::get<1>(i.param)}});
    });

TEST(Mechanism, FloatingParticleIsNamed) {
  // A small disk at the right edge, bonded to nothing and touching no wall.
  const Model m = test::t10_ucs_model(0.2, 0.0, {{200, 100, 1.0}});
  const int lone = static_cast<int>(m.particles.size()) - 1;
  const UcsTest ucs = test::t10_ucs();
  const std::string msg = solve_message(m, ucs.dofs(m));
  EXPECT_NE(msg.find("mechanism"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1 particle moves"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::to_string(lone)), std::string::npos) << msg;
}

TEST(Mechanism, DanglingParticleOnOneCentralBondIsFloppy) {
  // Central springs only (rotations eliminated); the extra disk touches only the last disk of
  // row 4 (x = 190), outside the specimen: one horizontal bond.
  const Model m = test::t10_ucs_model(0.0, 0.0, {{210, 10 + 4 * 20 * std::sqrt(3.0) / 2, 10}});
  const int tip = static_cast<int>(m.particles.size()) - 1;
  const UcsTest ucs = test::t10_ucs();
  const std::string msg = solve_message(m, ucs.dofs(m));
  EXPECT_NE(msg.find("mechanism"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::to_string(tip)), std::string::npos) << msg;
}

TEST(Mechanism, MissingPinLetsTheWholeSpecimenSlide) {
  const Model m = test::t10_ucs_model(0.2, 0.0);
  const DofMap no_pins = test::free_dofs(m);
  const std::string msg = solve_message(m, no_pins);
  EXPECT_NE(msg.find(std::to_string(m.particles.size()) + " particles move"), std::string::npos)
      << msg;
}

TEST(Mechanism, UniformRotationWithoutShearIsPinnedByTheTest) {
  const Model m = test::t10_ucs_model(0.0, 0.5);
  const UcsTest ucs = test::t10_ucs();
  // Only the x pin: the rotations can all turn together.
  const DofMap only_x = test::pinned_dofs(m, true, {{ucs.pinned_particle(m), 0}});
  EXPECT_NE(solve_message(m, only_x).find("mechanism"), std::string::npos);
  // The test's own DOF map pins the rotation too and solves.
  EXPECT_EQ(solve_message(m, ucs.dofs(m)), "");
}
