// solver.type = "auto" on real runs: what it chose and why in summary.json, a named solver kept,
// the answer equal to the chosen solver's named, what PETSc cannot take sent to CHOLMOD, and a
// 3D block where the predicted factor sends it to PETSc's matrix-free path, checked against
// CHOLMOD.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "drivers/run_case.hpp"
#include "drivers/run_punch.hpp"
#include "drivers/run_sweep.hpp"
#include "drivers/run_ucs3d.hpp"
#include "io/CaseFile.hpp"
#include "solvers/solver_choice.hpp"
#include "tests/builders.hpp"

using namespace bdem;

namespace {

const std::string kCases = std::string(BDEM_SOURCE_DIR) + "/cases/";
// The smallest 3D block (n x (n + 2) x n, 3 unknowns a particle) that auto sends to PETSc: 3,600
// unknowns, past SolverCostModel's 3e3.
constexpr int kAutoPetscBlock = 10;

StaticRun lattice(int N, std::vector<std::string> overrides, double ks_ratio = 0.2) {
  overrides.push_back("bonds.ks_ratio=" + std::to_string(ks_ratio));
  return run_static_case(parse_case(test::lattice_case(N), "auto.toml", overrides), "");
}

Ucs3dStaticRun block(int n, std::vector<std::string> overrides) {
  overrides.push_back("packing.nx=" + std::to_string(n));
  overrides.push_back("packing.ny=" + std::to_string(n + 2));
  overrides.push_back("packing.nz=" + std::to_string(n));
  return run_ucs3d_static_solve(load_case(kCases + "dlsm_ucs.toml", overrides), "");
}

double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0, n = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    d += (a[k] - b[k]) * (a[k] - b[k]), n += b[k] * b[k];
  return std::sqrt(d / n);
}

} // namespace

TEST(SolverAuto, TheDefaultIsAuto) {
  EXPECT_EQ(CaseConfig{}.solver.type, "auto");
}

// A small lattice: CHOLMOD by size, recorded, and the same answer bit for bit as CHOLMOD named.
TEST(SolverAuto, SmallModelsAreSolvedByCholmodAsBefore) {
  const StaticRun chosen = lattice(20, {}), named = lattice(20, {"solver.type=cholmod"});
  const auto& choice = chosen.summary["solver_choice"];
  EXPECT_EQ(choice["chosen"], "cholmod");
  EXPECT_NE(choice["why"].get<std::string>().find("below"), std::string::npos) << choice;
  EXPECT_EQ(chosen.summary["solver"], "cholmod");
  EXPECT_FALSE(chosen.summary["analysis_reused"].get<bool>());
  EXPECT_EQ(chosen.result.u, named.result.u);
  EXPECT_EQ(chosen.summary["nu"], named.summary["nu"]);
  // A named solver is not chosen: its summary is what it was.
  EXPECT_FALSE(named.summary.contains("solver_choice"));
}

TEST(SolverAuto, ANamedSolverIsKept) {
  const StaticRun petsc = lattice(20, {"solver.type=petsc"});
  EXPECT_EQ(petsc.summary["solver"], "petsc");
  EXPECT_FALSE(petsc.summary.contains("solver_choice"));
}

// The pair reading's K is not symmetric: PETSc's CG cannot take it, UMFPACK solves it.
TEST(SolverAuto, WhatPetscCannotTakeGoesToCholmodsSide) {
  const Ucs3dStaticRun pair = block(4, {"solver.type=auto", "bonds.dlsm_shear=pair"});
  const auto& choice = pair.summary["solver_choice"];
  EXPECT_EQ(choice["chosen"], "cholmod");
  EXPECT_NE(choice["why"].get<std::string>().find("non-symmetric"), std::string::npos) << choice;
  EXPECT_EQ(pair.summary["solver"], "umfpack");
  // bonds.floppy = "zero" refines with a factor.
  const StaticRun zero = lattice(20, {"bonds.floppy=zero"});
  EXPECT_NE(zero.summary["solver_choice"]["why"].get<std::string>().find("bonds.floppy"),
            std::string::npos);
  EXPECT_EQ(zero.summary["solver"], "cholmod");
}

// A 3D block past the bound goes to the matrix-free PETSc path, whose answer (checked: residual,
// mechanism check) is CHOLMOD's to the tolerance; the block below it goes to CHOLMOD.
TEST(SolverAuto, LargerBlocksGoToMatrixFreePetscSmallerToCholmod) {
  const Ucs3dStaticRun small = block(kAutoPetscBlock - 1, {"solver.type=auto"});
  EXPECT_EQ(small.summary["solver_choice"]["chosen"], "cholmod");
  EXPECT_EQ(small.summary["solver"], "cholmod");
  const Ucs3dStaticRun chosen = block(kAutoPetscBlock, {"solver.type=auto"});
  const Ucs3dStaticRun direct = block(kAutoPetscBlock, {"solver.type=cholmod"});
  const auto& s = chosen.summary;
  EXPECT_EQ(s["solver_choice"]["chosen"], "petsc") << s["solver_choice"];
  EXPECT_NE(s["solver_choice"]["why"].get<std::string>().find("unknowns, from"), std::string::npos)
      << s["solver_choice"];
  EXPECT_EQ(s["solver"], "petsc");
  EXPECT_EQ(s["operator"], "matrix-free");
  EXPECT_GT(s["mechanism_check"]["iterations"].get<int>(), 0);
  EXPECT_LT(s["residual"].get<double>(), 1e-8);
  EXPECT_LT(relative_difference(chosen.u, direct.u), 1e-8);
  EXPECT_NEAR(s["nu"].get<double>(), direct.summary["nu"].get<double>(), 1e-7);
  EXPECT_EQ(s["solver_choice"]["operator"], "matrix-free");
}

// A 2D lattice between the bounds (152,000 particles without rotations, 3.04e5 unknowns):
// CHOLMOD's analysis of its K predicts about half PETSc's time, and the CHOLMOD it then keeps
// solves with that analysis (reported as the solve's own), the answer bit for bit that of
// CHOLMOD named.
TEST(SolverAuto, BetweenTheBoundsCholmodsAnalysisDecidesAndIsKept) {
  const StaticRun chosen = lattice(390, {}, 0.0),
                  named = lattice(390, {"solver.type=cholmod"}, 0.0);
  const auto& choice = chosen.summary["solver_choice"];
  ASSERT_GT(chosen.summary["dofs"].get<double>(), SolverCostModel{}.direct_below_unknowns_2d);
  EXPECT_NE(choice["why"].get<std::string>().find("predicted factor"), std::string::npos) << choice;
  EXPECT_EQ(choice["predicted_seconds"].size(), 2u);
  EXPECT_EQ(choice["chosen"], "cholmod") << choice;
  EXPECT_EQ(chosen.summary["factor_flops"], named.summary["factor_flops"]);
  EXPECT_FALSE(chosen.summary["analysis_reused"].get<bool>());
  EXPECT_GT(chosen.summary["seconds"]["analyse"].get<double>(), 0);
  EXPECT_EQ(chosen.result.u, named.result.u);
}

// The 3D punch (6,400 unknowns, past the 3D bound): its matrix-free solve is not measured faster
// than CHOLMOD (docs/performance.md), which takes it, and says why.
TEST(SolverAuto, TheThreeDPunchGoesToCholmod) {
  const PunchRun punch =
      run_punch_case(load_case(kCases + "dlsm_punch.toml", {"packing.nx=40", "packing.ny=40"}), "");
  const auto& choice = punch.summary["solver_choice"];
  ASSERT_GT(punch.summary["dofs"].get<double>(), SolverCostModel{}.direct_below_unknowns_3d);
  EXPECT_EQ(choice["chosen"], "cholmod");
  EXPECT_NE(choice["why"].get<std::string>().find("UCS only"), std::string::npos) << choice;
  EXPECT_EQ(punch.summary["solver"], "cholmod");
}
