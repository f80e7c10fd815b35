// Exit 0 means a checked answer: the final checks every driver runs on its result before it is
// reported or written (drivers/result_checks). Each case here once finished "successfully" with
// garbage: E = -inf under an overflowing gravity, E = 0 with a wall spring that swallowed every
// digit, a cut that "ended" with the cutter jumping through the block, a step count that wrapped.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "drivers/UcsTest.hpp"
#include "drivers/result_checks.hpp"
#include "drivers/run_case.hpp"
#include "drivers/run_cutting.hpp"
#include "drivers/run_explicit.hpp"
#include "io/CaseFile.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {
// The message of what `f` throws as E, or "" when it does not.
template <class E, class F>
std::string thrown(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}
#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

const std::string small_ucs = "[packing]\nN = 6\n[bonds]\nks_ratio = 0.2\n";
} // namespace

TEST(ResultChecks, NonFiniteNumbersAreNamedByTheirPath) {
  nlohmann::json j = {{"nu", 0.3}, {"E", -INFINITY}, {"walls", {{{"fx", 1.0}}, {{"fx", NAN}}}}};
  const std::string m = thrown<ResultError>([&] { require_finite(j); });
  EXPECT_HAS(m, "E = -inf");
  EXPECT_HAS(m, "and 1 more");
  j["E"] = 1e10;
  EXPECT_HAS(thrown<ResultError>([&] { require_finite(j); }), "walls[1].fx = nan");
  j["walls"][1]["fx"] = 2.0;
  EXPECT_NO_THROW(require_finite(j));
}

TEST(ResultChecks, ACompressionThatDoesNotPushBackIsRefused) {
  UcsMeasures u;
  u.nu = 0.3, u.E = 1e9, u.force = 1e6, u.E_internal = 1e9, u.E_fit = 1e9, u.nu_fit = 0.3;
  u.E_plane_strain = 1e9, u.nu_plane_strain = 0.2;
  EXPECT_NO_THROW(check_compression(u, true));
  for (double bad : {0.0, -1.0, std::nan("")}) {
    UcsMeasures v = u;
    v.force = bad;
    EXPECT_HAS(thrown<ResultError>([&] { check_compression(v, true); }), "top-wall force");
    if (std::isfinite(bad)) {
      EXPECT_NO_THROW(check_compression(v, false)) << "gravity";
    }
  }
  UcsMeasures v = u;
  v.E = 0;
  EXPECT_HAS(thrown<ResultError>([&] { check_compression(v, true); }), "E = 0");
  v = u;
  v.nu_fit = INFINITY;
  EXPECT_HAS(thrown<ResultError>([&] { check_compression(v, false); }), "nu_fit = inf");
}

TEST(ResultChecks, StepCountsThatNoRunCanTakeAreRefused) {
  EXPECT_EQ(steps_needed(1.0, 0.25, "c", "k"), 4);
  EXPECT_EQ(steps_needed(1.0, 0.3, "c", "k"), 4);
  EXPECT_EQ(steps_needed(0.0, 0.3, "c", "k"), 0);
  for (const double dt : {1e-300, 0.0, std::nan("")})
    EXPECT_HAS(thrown<CaseError>([&] { steps_needed(10.0, dt, "c", "explicit.dt"); }),
               "no run can take (set by explicit.dt)");
  // 2^53 and past: the count would no longer be exact (a long cast past 2^63 wraps).
  EXPECT_HAS(thrown<CaseError>([&] { steps_needed(9007199254740992.0, 1.0, "c", "k"); }), "k");
}

TEST(ResultChecks, AWallThatJumpsThroughDisksIsRefused) {
  EXPECT_NO_THROW(check_wall_step(1.0, 0.04, 1.0, "c", "test.velocity")); // 4% of a radius per step
  const std::string m =
      thrown<CaseError>([&] { check_wall_step(1.0, 0.06, 1.0, "c", "test.velocity"); });
  EXPECT_HAS(m, "test.velocity = 1 m/s");
  EXPECT_HAS(m, "at most 0.833333 m/s");
}

// The solve itself: its residual within the bound (CHOLMOD 1e-9), finite net forces.
TEST(ResultChecks, AStaticSolveBeyondItsResidualBoundIsRefused) {
  StaticResult r;
  r.residual = 1e-15;
  EXPECT_NO_THROW(check_static_solve(r, direct_residual_bound));
  for (double bad : {1e-6, std::nan("")}) {
    r.residual = bad;
    EXPECT_HAS(thrown<ResultError>([&] { check_static_solve(r, direct_residual_bound); }),
               "exceeds its bound 1e-09");
  }
}

// The cases that exited 0 with garbage. Each is refused now, by the result check when no key
// bound stops it first (the case file's bounds may refuse some of these values up front: either
// is an error naming the problem, never exit 0).
// Parameter: the --set that loses the answer.
class StaticRunsThatLostTheirAnswer : public testing::TestWithParam<std::string> {};

TEST_P(StaticRunsThatLostTheirAnswer, Fail) {
  const std::string set = GetParam();
  std::string message;
  try {
    run_static_case(parse_case(small_ucs, "g.toml", {set}), "");
  } catch (const ModelError& e) { // ResultError or a mechanism
    message = e.what();
  } catch (const CaseError& e) {
    message = e.what();
  }
  EXPECT_FALSE(message.empty()) << set << " gave a result";
}

INSTANTIATE_TEST_SUITE_P(ResultChecks, StaticRunsThatLostTheirAnswer,
                         testing::Values("loads.gravity=1e300", "walls.kn=1e300"),
                         [](const auto& i) { return test::param_name(i.param); });

TEST(ResultChecks, ACutterFasterThanItsTimeStepAllowsIsRefused) {
  const std::string cut = test::rock_case(60, 30) +
                          "ks_ratio = 0.2\ntensile_strength = 2e6\ncohesion = 4e6\n[test]\n"
                          "type = \"cutting\"\n";
  // Before: the cutter crossed the cut length in a step or two and the run reported a cut.
  const std::string m = thrown<CaseError>(
      [&] { run_cutting_case(parse_case(cut, "cut.toml", {"test.cutter_speed=1e4"}), {}); });
  EXPECT_HAS(m, "test.cutter_speed");
  // Before: a tiny explicit.dt made the step count overflow to a negative number: "0 steps,
  // cutter travelled 0 m", exit 0.
  const std::string n = thrown<CaseError>(
      [&] { run_cutting_case(parse_case(cut, "cut.toml", {"explicit.dt=1e-15"}), {}); });
  EXPECT_HAS(n, "steps, which no run can take");
}
