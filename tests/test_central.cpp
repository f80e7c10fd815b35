// The central-force lattice (bonds.law = "central": normal springs only, points with ux, uy) on
// the paper's T100 UCS: against the affine theory at r = 0 (nu = (1 - r)/(3 + r) = 1/3), and
// against the bonded-disk law with ks = 0 and dWR = 0 on the same bonds, which is the same model
// with its rotations eliminated: the same nu, E and displacements.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "drivers/UcsTest.hpp"
#include "drivers/run_case.hpp"
#include "drivers/run_explicit.hpp"
#include "interactions/law_registry.hpp"
#include "solvers/CholmodSolver.hpp"
#include "tests/builders.hpp"

using namespace bdem;

namespace {
struct Ucs {
  Model m;
  StaticResult r;
  UcsMeasures me;
};

Ucs t100(const std::string& law) {
  Ucs u;
  u.m = test::triangle_model(100, 0.01, 0.0, 0.0);
  u.m.law.name = law;
  u.m.layout = bond_law_style(law).layout;
  const UcsTest ucs = test::lattice_ucs(100);
  ucs.apply(u.m);
  CholmodSolver s;
  u.r = solve_static(u.m, ucs.dofs(u.m), s);
  u.me = ucs.measure(u.m, u.r.u, u.r.reactions);
  return u;
}
} // namespace

TEST(CentralLaw, T100MatchesTheAffineTheoryAndTheBondedDiskWithoutShear) {
  const Ucs c = t100("central"), d = t100("bonded_disk");
  ASSERT_EQ(c.m.layout.components, 2);
  ASSERT_EQ(c.r.u.size(), 2 * c.m.particles.size());
  ASSERT_EQ(d.r.u.size(), 3 * d.m.particles.size());
  // Affine theory at r = 0 (the tolerance and E scale of Ucs/T100.MatchesTheAffineClosedForms).
  double alpha = 0;
  for (double l : c.m.bonds.length)
    alpha += l * l;
  const Bounds b = disk_bounds(c.m.particles);
  alpha /= b.width() * b.height();
  EXPECT_NEAR(c.me.nu, 1.0 / 3, 0.006);
  EXPECT_NEAR(c.me.E_internal / (alpha * 1e9 / 3), 1.0, 0.02);
  EXPECT_LT(c.r.residual, 1e-10);
  EXPECT_LT(c.r.force_residual, 1e-10);
  // The same model as the bonded disk with its rotations eliminated: same unknowns, same answer.
  EXPECT_EQ(c.r.unknowns, d.r.unknowns);
  EXPECT_NEAR(c.me.nu, d.me.nu, 1e-10 * d.me.nu);
  EXPECT_NEAR(c.me.E, d.me.E, 1e-10 * d.me.E);
  EXPECT_NEAR(c.me.force, d.me.force, 1e-10 * d.me.force);
  double most = 0, diff = 0;
  for (std::size_t p = 0; p < c.m.particles.size(); ++p)
    for (int a = 0; a < 2; ++a) {
      most = std::max(most, std::abs(d.r.u[3 * p + a]));
      diff = std::max(diff, std::abs(c.r.u[2 * p + a] - d.r.u[3 * p + a]));
    }
  EXPECT_LT(diff, 1e-10 * most);
}

TEST(CentralLaw, RefusesTheBondedDiskKeysByName) {
  const BondLawStyle& s = bond_law_style("central");
  BondLawParams p;
  EXPECT_NO_THROW(s.check(p));
  p.ks = 1e8;
  p.dwr = 0.5;
  p.lever = ShearLever::Radius;
  p.tensile_strength = 1e6;
  try {
    s.check(p);
    ADD_FAILURE() << "central took ks, dwr, a lever and a strength";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* key :
         {"bonds.ks_ratio", "bonds.dwr", "bonds.shear_lever", "bonds.tensile_strength"})
      EXPECT_NE(what.find(key), std::string::npos) << key << ": " << what;
    EXPECT_EQ(what.find("bonds.cohesion"), std::string::npos) << what;
  }
  EXPECT_EQ(s.stiff_components(p), 0b11);
  EXPECT_EQ(s.floating_components(p), 0);
}

TEST(CentralLaw, ACaseFileWithBondsLawCentralRunsThePointLattice) {
  // Through the case file: bonds.law picks the law, the model takes its layout, the UCS its
  // pins; the answer is the bonded disk's with ks = 0, dWR = 0 on the same packing.
  const auto run = [](const std::string& law) {
    const CaseConfig c = parse_case(
        "[packing]\ntype = \"triangle\"\nN = 30\ndiameter = 20.0\n[bonds]\nkn = 1e9\nlaw = \"" +
            law + "\"\n",
        "central.toml", {"test.displacement=0.01"});
    return run_static_case(c, "");
  };
  const StaticRun c = run("central"), d = run("bonded_disk");
  EXPECT_EQ(c.model.law.name, "central");
  EXPECT_TRUE(c.model.layout.same_as(DofLayout::point2d()));
  EXPECT_EQ(c.result.u.size(), 2 * c.model.particles.size());
  EXPECT_EQ(c.summary["parameters"]["law"], "central");
  EXPECT_FALSE(d.summary["parameters"].contains("law")); // the default's summary as it was
  EXPECT_NEAR(c.measures.nu, d.measures.nu, 1e-10 * d.measures.nu);
  EXPECT_NEAR(c.measures.E, d.measures.E, 1e-10 * d.measures.E);
  // Keys of the bonded disk are refused by name.
  EXPECT_THROW(
      {
        try {
          run_static_case(parse_case("[bonds]\nlaw = \"central\"\ndwr = 0.5\n", "bad.toml"), "");
        } catch (const CaseError& e) {
          EXPECT_NE(std::string(e.what()).find("bonds.dwr"), std::string::npos) << e.what();
          throw;
        }
      },
      CaseError);
}

// The explicit run of the point lattice against the bonded disks' with ks = 0 and dWR = 0 on the
// same bonds, whose rotations the UCS leaves out of the unknowns: the same model, so the same
// run (the central law's increment is the bonded disk's normal spring, operation for operation).
TEST(CentralLaw, ExplicitRunIsTheBondedDisksWithoutShearOrBending) {
  const auto run = [](const std::string& law) {
    return run_explicit_case(parse_case(test::lattice_case(20), "central.toml",
                                        {"bonds.law=" + law, "test.displacement=0.01"}),
                             {});
  };
  const ExplicitRun c = run("central"), d = run("bonded_disk");
  ASSERT_TRUE(c.converged);
  EXPECT_EQ(c.steps, d.steps);
  EXPECT_EQ(c.dt, d.dt);
  ASSERT_EQ(c.u.size(), 2 * c.model.particles.size());
  ASSERT_EQ(d.u.size(), 3 * d.model.particles.size());
  double most = 0, diff = 0;
  for (std::size_t p = 0; p < c.model.particles.size(); ++p) {
    EXPECT_EQ(d.u[3 * p + 2], 0.0) << "a rotation moved";
    for (int a = 0; a < 2; ++a) {
      most = std::max(most, std::abs(d.u[3 * p + a]));
      diff = std::max(diff, std::abs(c.u[2 * p + a] - d.u[3 * p + a]));
    }
  }
  EXPECT_GT(most, 0);
  EXPECT_LE(diff, 1e-12 * most);
  EXPECT_EQ(c.summary["energy"], d.summary["energy"]);
}

// Contacts push and rub disks, turning them: particles without rotations have none.
TEST(CentralLaw, ExplicitRunRefusesContacts) {
  const CaseConfig c = parse_case(test::lattice_case(10), "central.toml",
                                  {"bonds.law=central", "contacts.enabled=yes"});
  try {
    run_explicit_case(c, {});
    ADD_FAILURE() << "an explicit run of points took contacts";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("contacts"), std::string::npos) << e.what();
  }
}
