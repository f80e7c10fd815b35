// Singular systems are diagnosed with the particles involved, never solved into garbage.
#include <gtest/gtest.h>

#include <cmath>

#include "drivers/UcsTest.hpp"
#include "model/TrianglePacking.hpp"
#include "solvers/CholmodSolver.hpp"

using namespace bdem;

namespace {
Model ucs_model(double r, double dwr) {
  TrianglePacking t;
  t.n = 10;
  t.rows = 10;
  Model m;
  m.particles = t.build();
  m.bonds = find_bonds(m.particles, 0.2);
  m.law.kn = 1e9;
  m.law.ks = r * 1e9;
  m.law.dwr = dwr;
  return m;
}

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

TEST(Mechanism, WellPosedUcsSolvesForEveryStiffnessCombination) {
  for (double r : {0.0, 0.3})
    for (double dwr : {0.0, 0.5}) {
      Model m = ucs_model(r, dwr);
      const UcsTest ucs(0.01, 1e9, triangle_measure_row_y(20, 10));
      ucs.apply(m);
      CholmodSolver s;
      const StaticResult res = solve_static(m, ucs.dofs(m), s);
      EXPECT_LT(res.residual, 1e-10) << r << " " << dwr;
      EXPECT_LT(res.force_residual, 1e-9) << r << " " << dwr;
    }
}

TEST(Mechanism, FloatingParticleIsNamed) {
  Model m = ucs_model(0.2, 0.0);
  // A small disk at the right edge, bonded to nothing and touching no wall.
  const int lone = static_cast<int>(m.particles.size());
  m.particles.add(200, 100, 1.0, 2700);
  m.bonds = find_bonds(m.particles, 0.2);
  const UcsTest ucs(0.01, 1e9, triangle_measure_row_y(20, 10));
  ucs.apply(m);
  const std::string msg = solve_message(m, ucs.dofs(m));
  EXPECT_NE(msg.find("mechanism"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1 particle moves"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::to_string(lone)), std::string::npos) << msg;
}

TEST(Mechanism, DanglingParticleOnOneCentralBondIsFloppy) {
  Model m = ucs_model(0.0, 0.0); // central springs only: rotations eliminated
  const int tip = static_cast<int>(m.particles.size());
  // Touching only the last disk of row 4 (x = 190), outside the specimen: one horizontal bond.
  m.particles.add(210, 10 + 4 * 20 * std::sqrt(3.0) / 2, 10, 2700);
  m.bonds = find_bonds(m.particles, 0.2);
  const UcsTest ucs(0.01, 1e9, triangle_measure_row_y(20, 10));
  ucs.apply(m);
  const std::string msg = solve_message(m, ucs.dofs(m));
  EXPECT_NE(msg.find("mechanism"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::to_string(tip)), std::string::npos) << msg;
}

TEST(Mechanism, MissingPinLetsTheWholeSpecimenSlide) {
  Model m = ucs_model(0.2, 0.0);
  const UcsTest ucs(0.01, 1e9, triangle_measure_row_y(20, 10));
  ucs.apply(m);
  const DofMap no_pins(m.particles.size(), true);
  const std::string msg = solve_message(m, no_pins);
  EXPECT_NE(msg.find(std::to_string(m.particles.size()) + " particles move"), std::string::npos)
      << msg;
}

TEST(Mechanism, UniformRotationWithoutShearIsPinnedByTheTest) {
  Model m = ucs_model(0.0, 0.5);
  const UcsTest ucs(0.01, 1e9, triangle_measure_row_y(20, 10));
  ucs.apply(m);
  // Only the x pin: the rotations can all turn together.
  DofMap only_x(m.particles.size(), true);
  only_x.pin(ucs.pinned_particle(m), 0);
  EXPECT_NE(solve_message(m, only_x).find("mechanism"), std::string::npos);
  // The test's own DOF map pins the rotation too and solves.
  EXPECT_EQ(solve_message(m, ucs.dofs(m)), "");
}
