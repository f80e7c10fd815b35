// Gravity and starting explicit runs from static equilibrium (drivers/static_start): the weight is
// what the supports carry, in the static solve and in the explicit run begun from it; a run
// begun from that equilibrium stays in it where one begun at rest falls and rings; the energy
// books count the weights' work.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "drivers/CuttingTest.hpp"
#include "drivers/StrengthTest.hpp"
#include "drivers/run_case.hpp"
#include "drivers/run_explicit.hpp"
#include "drivers/static_start.hpp"
#include "explicit/ExplicitSolver.hpp"
#include "io/CaseFile.hpp"
#include "tests/builders.hpp"

using namespace bdem;

namespace {

double weight(const Model& m) {
  double w = 0;
  for (double mass : m.particles.mass)
    w += mass * m.gravity;
  return w;
}

// A 60 m x 30 m random block on the cutting case's walls, unbreakable, under 9.81 m/s^2; the
// cutter creeps (1 mm/s) so it stays clear of the block over the steps run here.
CaseConfig block_case(const std::string& extra = "") {
  return parse_case(test::rock_case(60, 30) +
                        "ks_ratio = 0.2\ndwr = 0.5\n[loads]\ngravity = 9.81\n[test]\n"
                        "type = \"cutting\"\ncutter_speed = 0.001\n[explicit]\ndamping = 0.0\n" +
                        extra,
                    "block.toml");
}

Model block(const CaseConfig& c) {
  double tp = 0, tb = 0;
  Model m = build_network(c, nullptr, tp, tb);
  m.segments = cutting_walls(c, cutting_geometry(c, m.particles));
  return m;
}

} // namespace

TEST(StaticStart, StaticSolveCarriesTheWeightOnTheWalls) {
  // The UCS with gravity: the two walls together carry the specimen's weight besides the load.
  CaseConfig c = parse_case("[packing]\nN = 10\n[bonds]\nks_ratio = 0.2\n[loads]\ngravity = 9.81\n",
                            "ucs.toml");
  const StaticRun r = run_static_case(c, "");
  double fy = 0;
  for (const auto& w : r.result.reactions)
    fy += w.fy;
  EXPECT_NEAR(fy, -weight(r.model), 1e-8 * weight(r.model)) << "the disks push the walls down";
  c.loads.gravity = 0;
  const StaticRun dry = run_static_case(c, "");
  double fy0 = 0;
  for (const auto& w : dry.result.reactions)
    fy0 += w.fy;
  EXPECT_NEAR(fy0, 0, 1e-8 * weight(r.model));
}

TEST(StaticStart, ExplicitRunBegunFromItCarriesTheWeightAndStaysThere) {
  const CaseConfig c = block_case();
  const Model m = block(c);
  const StaticStart st = static_start(c, m);
  EXPECT_GT(st.wall_contacts, 5u);
  EXPECT_LT(st.force_residual, 1e-8);
  ExplicitSolver s(m, test::free_dofs(m), explicit_params(c, m));
  s.start_from(st.u, st.forces);
  // The walls' push (before any step) is the weight: the bottom takes it, the sides what the
  // Poisson effect spreads, the cutter nothing.
  const auto& f = s.segment_walls()->wall_forces();
  double fy = 0;
  for (const auto& w : f)
    fy += w.fy;
  EXPECT_NEAR(fy, -weight(m), 1e-6 * weight(m));
  EXPECT_EQ(f[3].fx, 0.0);
  EXPECT_EQ(f[3].fy, 0.0);
  // Undamped, the run from equilibrium stays in it; the same run from rest falls onto the bottom
  // and rings.
  ExplicitSolver rest(m, test::free_dofs(m), explicit_params(c, m));
  double ke_static = 0, ke_rest = 0, drift = 0, u_max = 0;
  for (int k = 0; k < 2000; ++k) {
    s.step();
    rest.step();
    ke_static = std::max(ke_static, s.kinetic_energy());
    ke_rest = std::max(ke_rest, rest.kinetic_energy());
  }
  const auto u = s.displacement();
  for (std::size_t k = 0; k < u.size(); k += 3) {
    u_max = std::max(u_max, std::hypot(st.u[k], st.u[k + 1]));
    drift = std::max(drift, std::hypot(u[k] - st.u[k], u[k + 1] - st.u[k + 1]));
  }
  EXPECT_GT(ke_rest, 0);
  EXPECT_LT(ke_static, 1e-4 * ke_rest) << ke_static << " vs " << ke_rest;
  EXPECT_LT(drift, 1e-3 * u_max) << drift << " of " << u_max;
  // The books of the run from rest close with the weights' work: it went into the springs and
  // the motion.
  const EnergyBalance e = rest.energy();
  EXPECT_GT(e.gravity, 0);
  // (To 1%: the leapfrog conserves a linear model's books exactly, and the disks landing on the
  // bottom wall, a spring that pushes only, are where it is not linear.)
  EXPECT_LT(std::abs(e.unaccounted()), 0.01 * e.gravity) << e.unaccounted() << " of " << e.gravity;
}

TEST(StaticStart, ASpecimenOnAFrictionlessPlatenRestsOnIt) {
  // Nothing holds the specimen sideways (its sliding gets zero amplitude) and the top platen,
  // touching its highest disk at the start, is let go of as the weight pulls the disk away.
  const CaseConfig c = parse_case(
      test::rock_case(30, 60) +
          "ks_ratio = 0.2\ndwr = 0.5\ntensile_strength = 2e6\n[loads]\ngravity = 9.81\n[test]\n"
          "type = \"ucs_failure\"\n",
      "ucs.toml");
  double tp = 0, tb = 0;
  Model m = build_network(c, nullptr, tp, tb);
  m.segments = strength_platens(c, strength_geometry(c, m.particles));
  const StaticStart st = static_start(c, m);
  EXPECT_GE(st.rounds, 2) << "the top platen's contact must have been dropped";
  EXPECT_EQ(st.overstressed, 0u);
  ExplicitSolver s(m, test::free_dofs(m), explicit_params(c, m));
  s.start_from(st.u, st.forces);
  const auto& f = s.segment_walls()->wall_forces();
  EXPECT_NEAR(f[0].fy, -weight(m), 1e-6 * weight(m));
  EXPECT_EQ(f[1].fy, 0.0);
  // At rest it stays: no wave from switching the weight on, no sliding off the platen.
  double ke = 0;
  for (int k = 0; k < 1000; ++k) {
    s.step();
    ke = std::max(ke, s.kinetic_energy());
  }
  EXPECT_LT(ke, 1e-6 * s.elastic_energy()) << ke << " vs " << s.elastic_energy();
}

TEST(StaticStart, CaseKeysAndRefusals) {
  EXPECT_THROW(parse_case("[explicit]\nstart = \"equilibrium\"\n", "bad.toml"), CaseError);
  EXPECT_THROW(parse_case("[loads]\ngravity = -1.0\n", "bad.toml"), CaseError);
  const CaseConfig ucs =
      parse_case("[packing]\nN = 6\n[explicit]\nstart = \"static\"\n", "ucs.toml");
  try {
    run_explicit_case(ucs, {});
    ADD_FAILURE() << "the UCS's explicit run took explicit.start = static";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("segment walls"), std::string::npos) << e.what();
  }
}
