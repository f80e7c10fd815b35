// solver.type = "auto"'s decision (solvers/solver_choice) on made-up sizes and analyses: no
// solve is needed to see which backend a 1e7-unknown model would get.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "solvers/solver_choice.hpp"

using namespace bdem;

namespace {

SolverChoiceInput sized(double unknowns, int dim = 2) {
  SolverChoiceInput in;
  in.unknowns = unknowns;
  in.dim = dim;
  in.memory_bytes = 24e9;
  return in;
}

// 2D nested dissection on a lattice: entries growing as n log n and flops as n^1.5 from the
// 1e6-particle lattice's analysis (2e6 unknowns without rotations: 2.32e8 entries, 1.55e11
// flops; at 2e5 and 6e5 unknowns CHOLMOD gave 4.8e9 and 2.5e10, as n^1.5 says).
SolverChoiceInput analysed_2d(double unknowns) {
  SolverChoiceInput in = sized(unknowns);
  in.factor_nnz = 2.32e8 * (unknowns / 2e6) * std::log(unknowns) / std::log(2e6);
  in.factor_flops = 1.55e11 * std::pow(unknowns / 2e6, 1.5);
  return in;
}

} // namespace

TEST(SolverChoice, SmallModelsGetCholmodWithoutAnAnalysis) {
  const SolverCostModel m;
  for (double n : {30.0, 3e4, 0.99 * m.direct_below_unknowns_2d}) {
    const SolverChoice c = choose_solver(sized(n));
    EXPECT_EQ(c.chosen, "cholmod") << n;
    EXPECT_NE(c.why.find("below"), std::string::npos) << c.why;
    EXPECT_TRUE(direct_by_size(n, 2));
  }
  // 3D: the DLSM's factor grows faster; the bound is lower, and PETSc takes all above it.
  EXPECT_EQ(choose_solver(sized(0.99 * m.direct_below_unknowns_3d, 3)).chosen, "cholmod");
  EXPECT_EQ(choose_solver(sized(m.direct_below_unknowns_3d, 3)).chosen, "petsc");
  EXPECT_LT(m.direct_below_unknowns_3d, m.direct_below_unknowns_2d);
  EXPECT_FALSE(direct_by_size(m.direct_below_unknowns_2d, 2));
}

TEST(SolverChoice, BetweenTheBoundsTheAnalysisDecides) {
  const SolverCostModel m;
  const double n = 0.5 * (m.direct_below_unknowns_2d + m.iterative_from_unknowns_2d);
  EXPECT_TRUE(choose_solver(sized(n)).chosen.empty()); // not analysed: no answer yet
  SolverChoiceInput cheap = sized(n), dear = sized(n);
  cheap.factor_nnz = dear.factor_nnz = 10 * n;
  cheap.factor_flops = 1e-3 * m.cholmod_flop_rate; // about a millisecond of factor
  dear.factor_flops = 1e3 * m.cholmod_flop_rate;   // a quarter of an hour
  const SolverChoice a = choose_solver(cheap), b = choose_solver(dear);
  EXPECT_EQ(a.chosen, "cholmod");
  EXPECT_EQ(b.chosen, "petsc");
  EXPECT_LT(a.cholmod_seconds, a.petsc_seconds);
  EXPECT_GT(b.cholmod_seconds, b.petsc_seconds);
  EXPECT_NE(b.why.find("predicted factor"), std::string::npos) << b.why;
}

TEST(SolverChoice, TheLatticeCurveCrossesOnceBetweenTheBounds) {
  const SolverCostModel m;
  // The made-up analyses of a 2D lattice: CHOLMOD at the lower bound, PETSc at the upper one,
  // and one crossing between (the flops grow faster than the unknowns).
  EXPECT_EQ(choose_solver(analysed_2d(m.direct_below_unknowns_2d)).chosen, "cholmod");
  EXPECT_EQ(choose_solver(analysed_2d(m.iterative_from_unknowns_2d)).chosen, "petsc");
  int changes = 0;
  std::string last = "cholmod";
  for (double n = m.direct_below_unknowns_2d; n <= m.iterative_from_unknowns_2d; n *= 1.1) {
    const std::string c = choose_solver(analysed_2d(n)).chosen;
    changes += c != last;
    last = c;
  }
  EXPECT_EQ(changes, 1);
}

TEST(SolverChoice, LargeSingleSolvesGetPetscWithoutAnAnalysis) {
  const SolverCostModel m;
  for (double n : {m.iterative_from_unknowns_2d, 3e6, 3e7}) {
    const SolverChoice c = choose_solver(sized(n));
    EXPECT_EQ(c.chosen, "petsc") << n;
    EXPECT_FALSE(direct_by_size(n, 2));
  }
  EXPECT_EQ(choose_solver(sized(m.iterative_from_unknowns_3d, 3)).chosen, "petsc");
}

TEST(SolverChoice, ManySolvesSharingThePatternAnalyseFirst) {
  // A sweep's analysis is a small part of its many solves: it is made, and decides.
  SolverChoiceInput in = sized(2e6);
  in.solves = 16;
  EXPECT_TRUE(choose_solver(in).chosen.empty());
  in.factor_nnz = 2.3e8;
  in.factor_flops = 1.55e11;
  const SolverChoice c = choose_solver(in);
  EXPECT_FALSE(c.chosen.empty());
  EXPECT_NE(c.why.find("16 solves"), std::string::npos) << c.why;
  // In 3D the assembly an analysis needs costs more than the matrix-free solves: none is made.
  SolverChoiceInput block = sized(1e5, 3);
  block.solves = 16;
  EXPECT_EQ(choose_solver(block).chosen, "petsc");
  // All the solves are weighed: the prediction is 16 times one solve's.
  in.solves = 1;
  EXPECT_NEAR(c.cholmod_seconds, 16 * choose_solver(in).cholmod_seconds, 1e-9 * c.cholmod_seconds);
}

TEST(SolverChoice, AFactorBeyondTheMemoryGoesToPetsc) {
  const SolverCostModel m;
  SolverChoiceInput in = sized(5e5);
  in.factor_flops = 1; // as cheap as can be: only the memory speaks against it
  in.factor_nnz = 1e9; // 16 GB of factor
  in.memory_bytes = 24e9;
  const SolverChoice c = choose_solver(in);
  EXPECT_EQ(c.chosen, "petsc");
  EXPECT_NE(c.why.find("GB available"), std::string::npos) << c.why;
  in.memory_bytes = 2 * m.factor_bytes_per_entry * in.factor_nnz / m.factor_memory_fraction;
  EXPECT_EQ(choose_solver(in).chosen, "cholmod");
}

TEST(SolverChoice, WhatPetscCannotTakeGoesToCholmodAtAnySize) {
  for (double n : {1e3, 5e5, 3e7}) {
    SolverChoiceInput in = sized(n);
    in.petsc_refusal = "a non-symmetric stiffness";
    const SolverChoice c = choose_solver(in);
    EXPECT_EQ(c.chosen, "cholmod") << n;
    EXPECT_NE(c.why.find("non-symmetric"), std::string::npos) << c.why;
  }
}

TEST(SolverChoice, UnderMpirunOnlyPetsc) {
  SolverChoiceInput in = sized(1e3);
  in.distributed = true;
  EXPECT_EQ(choose_solver(in).chosen, "petsc");
}
