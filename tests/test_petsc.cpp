// The PETSc backend against CHOLMOD on the UCS cases, its default multigrid against GAMG on every
// level, its failure reporting, and the rigid-body modes it hands to the multigrid against the
// assembled stiffness.
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "assembly/assemble_stiffness.hpp"
#include "drivers/run_case.hpp"
#include "partition/parts.hpp"
#include "solvers/CholmodSolver.hpp"
#include "solvers/PetscSolver.hpp"
#include "statics/solver_input.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {

// PETSc options live in one process-wide database: each test inserts its own and removes them
// again, so that tests do not depend on their order.
class ScopedPetscOptions {
public:
  explicit ScopedPetscOptions(const std::string& options) {
    petsc_insert_options(options);
    std::istringstream s(options);
    for (std::string t; s >> t;)
      if (t.size() > 1 && t[0] == '-' && !std::isdigit(static_cast<unsigned char>(t[1])) &&
          t[1] != '.')
        names_.push_back(t);
  }
  ~ScopedPetscOptions() {
    for (const auto& n : names_)
      petsc_clear_option(n);
  }
  ScopedPetscOptions(const ScopedPetscOptions&) = delete;
  ScopedPetscOptions& operator=(const ScopedPetscOptions&) = delete;

private:
  std::vector<std::string> names_;
};

StaticRun ucs(int N, double r, const std::string& solver) {
  const CaseConfig c = parse_case(test::lattice_case(N), "ucs_petsc.toml",
                                  {"bonds.ks_ratio=" + std::to_string(r), "bonds.gap=0.2",
                                   "test.displacement=0.01", "solver.type=" + solver});
  return run_static_case(c, "");
}

double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0, n = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    d += (a[k] - b[k]) * (a[k] - b[k]), n += b[k] * b[k];
  return std::sqrt(d / n);
}

double norm(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x * x;
  return std::sqrt(s);
}

} // namespace

TEST(Petsc, MultigridMatchesCholmodOnT20WithoutRotations) {
  const ScopedPetscOptions o("-ksp_rtol 1e-12");
  const StaticRun ref = ucs(20, 0.0, "cholmod"), run = ucs(20, 0.0, "petsc");
  ASSERT_EQ(ref.result.u.size(), run.result.u.size());
  EXPECT_LT(relative_difference(run.result.u, ref.result.u), 1e-8);
  EXPECT_EQ(run.summary["solver"], "petsc");
  EXPECT_GT(run.summary["iterations"].get<int>(), 0);
  EXPECT_LT(run.summary["ksp_residual"].get<double>(), 1e-12);
  EXPECT_FALSE(ref.summary.contains("iterations")); // CHOLMOD's summary is unchanged
}

TEST(Petsc, MultigridMatchesCholmodOnT100InFewIterations) {
  const ScopedPetscOptions o("-ksp_rtol 1e-12");
  const StaticRun ref = ucs(100, 0.2, "cholmod"), run = ucs(100, 0.2, "petsc");
  EXPECT_LT(relative_difference(run.result.u, ref.result.u), 1e-8);
  EXPECT_LT(run.result.residual, 1e-11);
  const int its = run.result.stats.iterations;
  EXPECT_GT(its, 0);
  EXPECT_LT(its, 50);
  EXPECT_EQ(run.summary["ordering"], "cg+mg/gamg");
}

// The default preconditioner (bdem's finest level over GAMG) against GAMG on every level: the
// same answer, about as many iterations, and aggregates of about a particle's 2-ring (19 disks
// of a triangle lattice where none is taken yet). Bad aggregates (runs of a curve order were
// tried) took twice GAMG's iterations.
TEST(Petsc, ParticleMultigridConvergesLikeGamg) {
  const ScopedPetscOptions o("-ksp_rtol 1e-12");
  const StaticRun ref = ucs(100, 0.2, "cholmod"), run = ucs(100, 0.2, "petsc");
  int gamg_its = 0;
  {
    const ScopedPetscOptions g("-pc_type gamg");
    const StaticRun gamg = ucs(100, 0.2, "petsc");
    EXPECT_EQ(gamg.summary["ordering"], "cg+gamg");
    EXPECT_FALSE(gamg.summary.contains("multigrid"));
    EXPECT_LT(relative_difference(gamg.result.u, ref.result.u), 1e-8);
    gamg_its = gamg.result.stats.iterations;
  }
  EXPECT_LT(relative_difference(run.result.u, ref.result.u), 1e-8);
  const int its = run.result.stats.iterations;
  EXPECT_LE(its, gamg_its * 5 / 4 + 1) << "GAMG took " << gamg_its;
  ASSERT_TRUE(run.summary.contains("multigrid"));
  const long particles = run.summary["particles"].get<long>();
  const long aggregates = run.summary["multigrid"]["aggregates"].get<long>();
  EXPECT_GT(aggregates, particles / 30);
  EXPECT_LT(aggregates, particles / 8);
  EXPECT_EQ(run.summary["multigrid"]["coarse_rows"].get<long>(), 3 * aggregates);
}

// -bdem_particle_mg 0 gives GAMG on every level, as -bdem_pc_type gamg (or -pc_type gamg) does.
// Parameter: the options that switch it off.
class ParticleMultigridOff : public testing::TestWithParam<const char*> {};

TEST_P(ParticleMultigridOff, CanBeSwitchedOff) {
  const char* options = GetParam();
  const ScopedPetscOptions o(options);
  const StaticRun run = ucs(20, 0.2, "petsc");
  EXPECT_EQ(run.summary["ordering"], "cg+gamg") << options;
  EXPECT_FALSE(run.summary.contains("multigrid")) << options;
}

INSTANTIATE_TEST_SUITE_P(Petsc, ParticleMultigridOff,
                         testing::Values("-bdem_particle_mg 0", "-bdem_pc_type gamg",
                                         "-pc_type gamg"),
                         [](const auto& i) { return test::param_name(i.param); });

// The particle multigrid is a registered PC type: -bdem_pc_type bdempmg (or -pc_type bdempmg)
// picks it as any other type is picked, and it is the default's own preconditioner: the same
// aggregates, iterations and answer, bit for bit.
// Parameter: the options that pick it.
class RegisteredParticleMultigrid : public testing::TestWithParam<const char*> {};

TEST_P(RegisteredParticleMultigrid, IsTheDefault) {
  const StaticRun def = ucs(30, 0.2, "petsc");
  ASSERT_TRUE(def.summary.contains("multigrid"));
  const char* options = GetParam();
  const ScopedPetscOptions o(options);
  const StaticRun run = ucs(30, 0.2, "petsc");
  EXPECT_EQ(run.summary["ordering"], "cg+mg/gamg") << options;
  EXPECT_EQ(run.summary["multigrid"], def.summary["multigrid"]) << options;
  EXPECT_EQ(run.result.stats.iterations, def.result.stats.iterations) << options;
  EXPECT_EQ(run.result.u, def.result.u) << options;
}

INSTANTIATE_TEST_SUITE_P(Petsc, RegisteredParticleMultigrid,
                         testing::Values("-bdem_pc_type bdempmg", "-pc_type bdempmg"),
                         [](const auto& i) { return test::param_name(i.param); });

// bdem's solver objects take their options under the prefix bdem_, and the same options without
// it still reach them: both spellings change the solve, and where both are given the prefixed
// one wins (the plain one is not refused as unused: it was read under its other name).
TEST(Petsc, OptionsReachTheSolveWithAndWithoutThePrefix) {
  for (const char* options : {"-ksp_rtol 1e-3", "-bdem_ksp_rtol 1e-3"}) {
    const ScopedPetscOptions o(options);
    const StaticRun run = ucs(20, 0.2, "petsc");
    EXPECT_GT(run.result.stats.residual, 1e-8) << options << ": the tolerance did not apply";
    EXPECT_LT(run.result.stats.residual, 1e-3) << options;
  }
  const ScopedPetscOptions o("-ksp_rtol 1e-3 -bdem_ksp_rtol 1e-13");
  EXPECT_LT(ucs(20, 0.2, "petsc").result.stats.residual, 1e-13);
}

// The prefixed copies of plain options live only while bdem's objects read them: after a solve
// the database holds what the user put there and nothing else, so a later solve (a sweep's next
// point, the next test) is not steered by options that were removed since.
TEST(Petsc, PrefixedCopiesOfPlainOptionsDoNotOutliveTheSolve) {
  {
    const ScopedPetscOptions o("-ksp_max_it 2");
    EXPECT_THROW(ucs(20, 0.2, "petsc"), SolveFailed);
    PetscBool copy = PETSC_TRUE;
    ASSERT_EQ(PetscOptionsHasName(nullptr, nullptr, "-bdem_ksp_max_it", &copy), 0);
    EXPECT_FALSE(copy);
  }
  EXPECT_LT(ucs(20, 0.2, "petsc").result.stats.residual, 1e-10);
}

TEST(Petsc, DefaultToleranceIsTenToTheMinusTen) {
  const StaticRun run = ucs(20, 0.2, "petsc");
  EXPECT_LT(run.result.stats.residual, 1e-10);
  EXPECT_GT(run.result.stats.residual, 1e-15); // an iterative answer, not a direct one
}

TEST(Petsc, OwnCholeskyMatchesCholmod) {
  const ScopedPetscOptions o("-ksp_type preonly -pc_type cholesky");
  const StaticRun ref = ucs(20, 0.2, "cholmod"), run = ucs(20, 0.2, "petsc");
  EXPECT_LT(relative_difference(run.result.u, ref.result.u), 1e-10);
  EXPECT_EQ(run.summary["ordering"], "preonly+cholesky");
}

TEST(Petsc, MumpsCholeskyMatchesCholmod) {
  const ScopedPetscOptions o(
      "-ksp_type preonly -pc_type cholesky -pc_factor_mat_solver_type mumps");
  const StaticRun ref = ucs(20, 0.0, "cholmod"), run = ucs(20, 0.0, "petsc");
  EXPECT_LT(relative_difference(run.result.u, ref.result.u), 1e-10);
}

TEST(Petsc, NonConvergenceThrowsWithTheReason) {
  const ScopedPetscOptions o("-ksp_max_it 1");
  try {
    ucs(20, 0.2, "petsc");
    FAIL() << "one CG iteration cannot converge to 1e-10";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("DIVERGED_ITS"), std::string::npos) << e.what();
  }
}

// The near-null space the static solve hands the solvers (model/DofLayout's rigid-body modes in
// the unknowns). ks/kn = r and dwr: with rotations (ks > 0, bending sub-springs) and without them
// (ks = 0, dwr = 0: the rotation is eliminated and the mode is (-y, x) alone).
class RigidBodyModes : public testing::TestWithParam<std::pair<double, double>> {};

TEST_P(RigidBodyModes, AreNullVectorsOfTheFreeStiffness) {
  const auto [r, dwr] = GetParam();
  const Model m = test::triangle_model(12, 0.01, r, dwr);
  const double ks = m.law.ks;
  const DofMap dofs = test::free_dofs(m, ks != 0 || dwr != 0); // no walls, no pins: free-free
  StiffnessAssembler a(m, dofs);
  a.assemble();
  const SymmetricMatrix& K = a.matrix();
  const UnknownLayout layout = unknown_layout(m, dofs);
  const auto& modes = layout.near_null_space;
  ASSERT_EQ(modes.size(), 3u);
  EXPECT_EQ(layout.block_size, dofs.rotations() ? 3 : 2);
  // Scale of K: its largest diagonal entry, times the mode's size.
  double kmax = 0;
  for (double d : K.diagonal())
    kmax = std::max(kmax, std::abs(d));
  for (std::size_t k = 0; k < modes.size(); ++k) {
    ASSERT_EQ(static_cast<long>(modes[k].size()), K.n);
    EXPECT_LT(norm(K.multiply(modes[k])), 1e-12 * kmax * norm(modes[k]))
        << "mode " << k << ", ks " << ks;
  }
  // And a generic vector is not annihilated (the check has teeth).
  std::vector<double> v(K.n);
  for (long i = 0; i < K.n; ++i)
    v[i] = std::sin(0.37 * static_cast<double>(i));
  EXPECT_GT(norm(K.multiply(v)), 1e-3 * kmax * norm(v));
}

INSTANTIATE_TEST_SUITE_P(Petsc, RigidBodyModes,
                         testing::Values(std::pair{0.3, 0.5}, std::pair{0.0, 0.0}),
                         [](const auto& i) {
                           return test::param_name({{"r", i.param.first}, {"dwr", i.param.second}});
                         });

// Every rank hands the same modes: a part's rotation turns about the whole model's centroid
// (its owned particles summed over the ranks; here, on one process, the owned particles of rank
// 0 of 2), not about the centroid of the particles it holds, ghosts and all.
TEST(Petsc, APartsRotationTurnsAboutTheOwnedParticlesCentroid) {
  const Model m = test::triangle_model(12, 0.01, 0.3, 0.5);
  const DofMap whole = test::free_dofs(m);
  const Model part = cut_part(m, 0, 2);
  const DofMap dofs = part_dofs(whole, part.part);
  ASSERT_GT(part.particles.size(), part.owned()); // ghosts
  double c[2] = {0, 0}, all[2] = {0, 0};
  for (std::size_t p = 0; p < part.particles.size(); ++p) {
    const double x = part.particles.x[p], y = part.particles.y[p];
    all[0] += x, all[1] += y;
    if (p < part.owned()) c[0] += x, c[1] += y;
  }
  const double n = static_cast<double>(part.particles.size()),
               o = static_cast<double>(part.owned());
  // The shift matters: the local particles' centroid lies elsewhere.
  EXPECT_GT(std::hypot(all[0] / n - c[0] / o, all[1] / n - c[1] / o), 1.0);
  const BlockSystem s = block_system(part, dofs);
  ASSERT_EQ(s.near_null_space.size(), 3u);
  const auto& rotation = s.near_null_space[2];
  for (std::size_t p = 0; p < part.particles.size(); ++p) {
    const double x = part.particles.x[p] - c[0] / o, y = part.particles.y[p] - c[1] / o;
    EXPECT_NEAR(rotation[dofs.index(p, 0)], -y, 1e-9) << p;
    EXPECT_NEAR(rotation[dofs.index(p, 1)], x, 1e-9) << p;
    EXPECT_EQ(rotation[dofs.index(p, 2)], 1.0) << p;
  }
}

// The two ways into PETSc: from block rows (what solve_static uses: in Hilbert order, each rank
// its own) and from an assembled SymmetricMatrix in the model's order (what the mechanism
// diagnosis uses), with the layout of its unknowns and without one (a generic matrix: the
// block-constant near-null space), on a UCS model whose pinned DOFs are padded; all against
// CHOLMOD. Parameter: ks/kn.
class ModelAndAssembledPaths : public testing::TestWithParam<double> {};

TEST_P(ModelAndAssembledPaths, GiveCholmodsAnswer) {
  const ScopedPetscOptions o("-ksp_rtol 1e-12");
  const double r = GetParam();
  const std::string text = test::lattice_case(30) + "[test]\ndisplacement = 0.01\n";
  const CaseConfig c = parse_case(text, "paths.toml", {"bonds.ks_ratio=" + std::to_string(r)});
  const PreparedUcs prep = prepare_ucs(c, nullptr);
  const Model& m = prep.model;
  const DofMap& dofs = prep.dofs;
  ASSERT_LT(dofs.size(), 3 * static_cast<long>(m.particles.size())); // pins: padding in PETSc
  StiffnessAssembler a(m, dofs);
  a.assemble();
  const auto f = a.wall_load();
  CholmodSolver direct;
  direct.analyse(a.matrix());
  direct.factor(a.matrix());
  const auto x_ref = direct.solve(f);

  PetscSolver from_blocks;
  EXPECT_TRUE(from_blocks.builds_from_blocks());
  EXPECT_FALSE(from_blocks.factor_blocks(block_system(m, dofs))); // a new structure
  const auto x1 = from_blocks.solve(f);
  EXPECT_LT(relative_difference(x1, x_ref), 1e-9) << "ks/kn " << r;
  EXPECT_TRUE(from_blocks.factor_blocks(block_system(m, dofs))); // the same again: kept
  EXPECT_EQ(from_blocks.stats().analyses, 1);
  EXPECT_LT(relative_difference(from_blocks.solve(f), x_ref), 1e-9);

  for (const bool laid_out : {true, false}) {
    PetscSolver assembled;
    if (laid_out) assembled.set_unknown_layout(unknown_layout(m, dofs));
    assembled.analyse(a.matrix());
    assembled.factor(a.matrix());
    EXPECT_LT(relative_difference(assembled.solve(f), x_ref), 1e-9)
        << "ks/kn " << r << (laid_out ? "" : ", no layout");
  }
}

INSTANTIATE_TEST_SUITE_P(Petsc, ModelAndAssembledPaths, testing::Values(0.0, 0.2),
                         [](const auto& i) {
                           return test::param_name({{"r", i.param}});
                         });

// A mechanism on the PETSc path (which never assembles a SymmetricMatrix) is still diagnosed:
// the solve falls back to the assembled matrix and names the particle, as CHOLMOD's does.
TEST(Petsc, MechanismIsDiagnosedThroughTheAssembledFallback) {
  // A disk bonded to nothing, touching no wall.
  const Model m = test::t10_ucs_model(0.2, 0.0, {{200, 100, 1.0}});
  const int lone = static_cast<int>(m.particles.size()) - 1;
  const UcsTest ucs = test::t10_ucs();
  PetscSolver s;
  try {
    solve_static(m, ucs.dofs(m), s);
    FAIL() << "a floating particle must not solve";
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("1 particle moves"), std::string::npos) << msg;
    EXPECT_NE(msg.find(std::to_string(lone)), std::string::npos) << msg;
  }
}

// Solves that change only values (a stiffness sweep) keep PETSc's structure: one analysis.
TEST(Petsc, ValueOnlyChangesKeepTheStructure) {
  const ScopedPetscOptions o("-ksp_rtol 1e-12");
  const std::string text = test::lattice_case(20) + "[solver]\ntype = \"petsc\"\n";
  StaticSession session;
  for (double r : {0.2, 0.4, 0.6}) {
    const CaseConfig c = parse_case(text, "sweep.toml", {"bonds.ks_ratio=" + std::to_string(r)});
    const StaticRun run = run_static_case(c, "", &session);
    EXPECT_EQ(run.summary["analysis_reused"].get<bool>(), r != 0.2) << r;
    CaseConfig direct = c;
    direct.solver.type = "cholmod";
    EXPECT_LT(relative_difference(run.result.u, run_static_case(direct, "").result.u), 1e-9) << r;
  }
  EXPECT_EQ(session.solver->stats().analyses, 1);
}

// A rank's part (cut_part) takes PETSc's distributed numbering: owned blocks after the lower
// ranks', ghosts through an application ordering, measures summed over the ranks. On one rank
// the part is the whole model in curve order: the same answer, the same readings, and a mechanism
// is reported (not diagnosed: no rank of a distributed run holds the whole matrix).
TEST(Petsc, OneRanksPartSolvesAsTheWholeModel) {
  const ScopedPetscOptions o("-ksp_rtol 1e-12");
  const std::string text = test::lattice_case(30) + "ks_ratio = 0.2\n[test]\ndisplacement = 0.01\n";
  const PreparedUcs prep = prepare_ucs(parse_case(text, "part.toml", {}), nullptr);
  PetscSolver whole_solver, part_solver;
  const StaticResult whole = solve_static(prep.model, prep.dofs, whole_solver);
  const Model part = cut_part(prep.model, 0, 1);
  const DofMap dofs = part_dofs(prep.dofs, part.part);
  const StaticResult r = solve_static(part, dofs, part_solver);
  EXPECT_EQ(r.unknowns, whole.unknowns);
  std::vector<double> u(whole.u.size());
  for (std::size_t k = 0; k < part.particles.size(); ++k)
    for (int c = 0; c < 3; ++c)
      u[3 * part.part.global_id[k] + c] = r.u[3 * k + c];
  EXPECT_LT(relative_difference(u, whole.u), 1e-9);
  EXPECT_LT(r.force_residual, 1e-9);
  for (std::size_t w = 0; w < whole.reactions.size(); ++w)
    EXPECT_NEAR(r.reactions[w].normal, whole.reactions[w].normal,
                1e-9 * std::abs(whole.reactions[w].normal));
  const UcsFrame f = prep.ucs.frame(prep.model);
  const UcsMeasures a = prep.ucs.measure(prep.model, whole.u, whole.reactions);
  const UcsMeasures b = prep.ucs.measure(f, part, r.u, r.reactions);
  EXPECT_NEAR(b.nu, a.nu, 1e-9);
  EXPECT_NEAR(b.nu_fit, a.nu_fit, 1e-9);
  EXPECT_NEAR(b.E, a.E, 1e-9 * a.E);
  EXPECT_EQ(b.fit_particles, a.fit_particles);

  const Model loose = test::t10_ucs_model(0.2, 0.0, {{200, 100, 1.0}}); // a disk bonded to nothing
  const UcsTest ucs = test::t10_ucs();
  const Model loose_part = cut_part(loose, 0, 1);
  PetscSolver s;
  EXPECT_THROW(solve_static(loose_part, part_dofs(ucs.dofs(loose), loose_part.part), s),
               ModelError);
}

// Faults (ctest label `faults`): the PETSc path fails where CHOLMOD does, with the same
// diagnosis, and never takes an answer its own check has not passed.
namespace {
// T10 UCS model (ks/kn = r) with three more disks bonded in a triangle: floating right of the
// specimen, or hanging from the last disk of row 4 (x = 190) on one bond.
Model with_triangle(double r, bool hanging) {
  const double h = 20 * std::sqrt(3.0) / 2, x = hanging ? 210 : 400, y = hanging ? 10 + 4 * h : 100;
  return test::t10_ucs_model(r, 0.0, {{x, y, 10}, {x + 20, y, 10}, {x + 10, y + h, 10}});
}

std::string mechanism_message(const Model& m, const DofMap& dofs) {
  PetscSolver s;
  try {
    solve_static(m, dofs, s);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "solved";
}
} // namespace

// CG converges on these systems (the load does no work on the mechanism) to one of their
// equilibria; the check after the set-up finds the null space and names the three disks, as
// CHOLMOD's diagnosis does: floating, and hanging on one bond with rotations (ks > 0) and
// without them (ks = 0, dwr = 0: a central-force hinge). Parameters: hanging, ks/kn.
class ClustersOffTheSpecimen : public testing::TestWithParam<std::tuple<bool, double>> {};

TEST_P(ClustersOffTheSpecimen, AreNamed) {
  const auto [hanging, r] = GetParam();
  const Model m = with_triangle(r, hanging);
  const long first = static_cast<long>(m.particles.size()) - 3;
  const UcsTest ucs = test::t10_ucs();
  const std::string msg = mechanism_message(m, ucs.dofs(m));
  EXPECT_NE(msg.find("3 particles move"), std::string::npos) << hanging << " " << r << msg;
  EXPECT_NE(msg.find(std::to_string(first) + ", " + std::to_string(first + 1) + ", " +
                     std::to_string(first + 2)),
            std::string::npos)
      << msg;
  CholmodSolver direct; // the reference names the same disks
  try {
    solve_static(m, ucs.dofs(m), direct);
    ADD_FAILURE() << "CHOLMOD solved it";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), msg);
  }
}

INSTANTIATE_TEST_SUITE_P(PetscFaults, ClustersOffTheSpecimen,
                         testing::Combine(testing::Bool(), testing::Values(0.0, 0.2)),
                         [](const auto& i) {
                           return test::param_name(std::get<0>(i.param) ? "hanging" : "floating",
                                                   {{"r", std::get<1>(i.param)}});
                         });

// A rank's part (what every rank of a distributed run holds) is diagnosed on PETSc's own
// distributed matrix, with ids in the whole model's numbering (here the part is the whole model
// in curve order, so the part's local ids differ from the model's).
TEST(PetscFaults, MechanismInAPartIsNamedInTheWholeModelsIds) {
  const Model m = with_triangle(0.2, true);
  const UcsTest ucs = test::t10_ucs();
  const Model part = cut_part(m, 0, 1);
  const long first = static_cast<long>(m.particles.size()) - 3;
  const std::string msg = mechanism_message(part, part_dofs(ucs.dofs(m), part.part));
  EXPECT_NE(msg.find("3 particles move"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::to_string(first) + ", " + std::to_string(first + 1)), std::string::npos)
      << msg;
}

// Options that stop early, or make no iterations, never give an accepted answer: bdem's own
// ||b - K u|| / ||b|| against the tolerance asked for decides, with PETSc's reason said.
// Parameter: the PETSc options.
class AnswersThatMissTheTolerance : public testing::TestWithParam<const char*> {};

TEST_P(AnswersThatMissTheTolerance, AreRefused) {
  const char* options = GetParam();
  const ScopedPetscOptions o(options);
  try {
    ucs(20, 0.2, "petsc");
    ADD_FAILURE() << options << " gave an accepted answer";
  } catch (const SolveFailed& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("true residual"), std::string::npos) << msg;
    EXPECT_NE(msg.find("_ITS"), std::string::npos) << options << ": " << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << options << ": " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(PetscFaults, AnswersThatMissTheTolerance,
                         testing::Values("-ksp_max_it 2", "-ksp_max_it 0",
                                         "-ksp_type preonly -pc_type jacobi"),
                         [](const auto& i) { return test::param_name(i.param); });

// A misspelt option is refused by name (PETSc's options-left list), not silently ignored;
// -options_left 0 lets the run go on with a warning.
TEST(PetscFaults, UnusedOptionsAreRefusedByName) {
  {
    const ScopedPetscOptions o("-ksp_rtoll 1e-12");
    try {
      ucs(20, 0.2, "petsc");
      ADD_FAILURE() << "-ksp_rtoll was ignored";
    } catch (const SolverOptionError& e) {
      EXPECT_NE(std::string(e.what()).find("-ksp_rtoll 1e-12"), std::string::npos) << e.what();
    }
  }
  const ScopedPetscOptions o("-ksp_rtoll 1e-12 -options_left 0");
  EXPECT_LT(ucs(20, 0.2, "petsc").result.residual, 1e-10);
}

// Options under bdem's prefix act on the static solve as the plain ones do: one that stops early
// fails the solve with PETSc's reason, a misspelt one is refused by its name.
TEST(PetscFaults, PrefixedOptionsAreCheckedAsThePlainOnes) {
  {
    const ScopedPetscOptions o("-bdem_ksp_max_it 1");
    try {
      ucs(20, 0.2, "petsc");
      ADD_FAILURE() << "-bdem_ksp_max_it 1 gave an accepted answer";
    } catch (const SolveFailed& e) {
      EXPECT_NE(std::string(e.what()).find("DIVERGED_ITS after 1 iterations"), std::string::npos)
          << e.what();
    }
  }
  const ScopedPetscOptions o("-bdem_ksp_rtoll 1e-12");
  try {
    ucs(20, 0.2, "petsc");
    ADD_FAILURE() << "-bdem_ksp_rtoll was ignored";
  } catch (const SolverOptionError& e) {
    EXPECT_NE(std::string(e.what()).find("never used 1 option: -bdem_ksp_rtoll 1e-12"),
              std::string::npos)
        << e.what();
  }
}

// bonds.floppy = "remove" with the PETSc backend removes what it removes with CHOLMOD and gives
// the same answer (its rounds removed nothing before, and the solve after them met the mechanism).
TEST(PetscFaults, FloppyParticlesAreRemovedAsWithCholmod) {
  const std::string text = "[packing]\ntype = \"random\"\nwidth = 400.0\nheight = 400.0\n"
                           "[bonds]\ntarget_cn = 4.0\nks_ratio = 0.0\nfloppy = \"remove\"\n";
  const StaticRun direct = run_static_case(parse_case(text, "f.toml"), "");
  const StaticRun krylov = run_static_case(parse_case(text, "f.toml", {"solver.type=petsc"}), "");
  ASSERT_GT(direct.summary["floppy_removed"].get<std::size_t>(), 0u);
  EXPECT_EQ(krylov.summary["floppy_removed"], direct.summary["floppy_removed"]);
  EXPECT_NEAR(krylov.measures.nu, direct.measures.nu, 1e-7);
  EXPECT_NEAR(krylov.measures.E / direct.measures.E, 1.0, 1e-7);
}
