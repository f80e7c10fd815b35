// The matrix-free static solve's refusal of an unstable DLSM block
// (statics/matrix_free_instability: LOBPCG on the operator, preconditioned on the solve's
// stand-in), checked against the dense spectrum as the assembled diagnosis is
// (tests/test_instability.cpp). PETSc's, so in bdem_petsc_tests (leak checks off for OpenMPI's
// plugins).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <string>

#include "assembly/MatrixFreeStiffness.hpp"
#include "assembly/PairwiseBlockRows.hpp"
#include "solvers/CholmodSolver.hpp"
#include "solvers/PetscSolver.hpp"
#include "statics/instability.hpp"
#include "statics/matrix_free_instability.hpp"
#include "statics/matrix_free_solve.hpp"
#include "statics/solver_input.hpp"
#include "tests/pressed_block.hpp"

using namespace bdem;

namespace {
using test::lowest_at;
using test::PressedBlock;
using test::refusal;

// The matrix-free solve (no K assembled: the paper's block does not fit a direct solver) says
// the same: LOBPCG on the operator, preconditioned on the solve's stand-in, finds the dense
// lowest eigenpair, the message places it on the surface, and its Newton limit is where the
// dense spectrum changes sign.
TEST(Instability, TheMatrixFreeSolveSaysWhereAndFromWhichKsItIsUnstable) {
  const PressedBlock b(-0.6);
  PetscSolver petsc;
  const std::string what = refusal([&] { solve_static_matrix_free(b.m, b.dofs, petsc); });
  EXPECT_NE(what.find("not positive definite: the model is unstable"), std::string::npos) << what;
  EXPECT_NE(what.find("faces"), std::string::npos) << what;
  EXPECT_NE(what.find("moves particle"), std::string::npos) << what;
  const auto at = what.find("stable for ks/kn above ");
  ASSERT_NE(at, std::string::npos) << what;
  const double limit = std::stod(what.substr(at + 23));
  EXPECT_GT(lowest_at(limit + 2e-4), 0.0) << limit;
  EXPECT_LT(lowest_at(limit - 2e-4), 0.0) << limit;

  // The eigenpair itself, from the preconditioner a set-up on the block leaves (its probe
  // refuses the block; the operator must outlive the preconditioner, whose finest smoother
  // applies it).
  const MatrixFreeStiffness K(b.m, b.dofs);
  PetscSolver fresh;
  EXPECT_THROW(
      fresh.factor_operator(
          K, block_system(b.m, b.dofs, std::make_unique<PairwiseBlockRows>(b.m, b.dofs, 0))),
      SingularSystem);
  const MatrixFreeInstability found = find_matrix_free_instability(b.m, b.dofs, fresh);
  ASSERT_TRUE(found.converged);
  const auto es = PressedBlock::eigen(b.K());
  EXPECT_NEAR(found.lowest, es.eigenvalues()[0], 1e-9 * es.eigenvalues().maxCoeff());
  const Eigen::VectorXd v = es.eigenvectors().col(0);
  const Eigen::Map<const Eigen::VectorXd> mode(found.mode.data(), v.size());
  EXPECT_GT(std::abs(mode.dot(v)), 0.9999);
  EXPECT_LT(found.iterations, 300) << "a preconditioned eigensolver needs tens of iterations";
}

// On a larger block the surface's unstable modes cluster and one vector does not settle on the
// lowest (12 x 14 x 6 at -0.6: the value still falls 2e-4 kn every 20 iterations after 400); a
// block of vectors holds the cluster: the refusal places the mode on the surface (the assembled
// diagnosis: faces 72%, edges 18%, interior 10%) and names the limit the assembled bisection
// (CHOLMOD, statics/instability) finds for the same block.
TEST(Instability, TheMatrixFreeSolveOfALargerBlockNamesTheAssembledLimit) {
  Model m = test::cubic_dlsm_model(12, 14, 6, -0.6);
  test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
  const DofMap dofs = test::pressed_cubic_dofs(m, 12, 14, 6);
  PetscSolver petsc;
  const std::string what = refusal([&] { solve_static_matrix_free(m, dofs, petsc); });
  EXPECT_NE(what.find("the model is unstable, a mode of negative energy lives on the faces"),
            std::string::npos)
      << what;
  const auto at = what.find("interior ");
  ASSERT_NE(at, std::string::npos) << what;
  EXPECT_LT(std::stod(what.substr(at + 9)), 20) << what; // per cent: on the surface
  const auto from = what.find("stable for ks/kn above ");
  ASSERT_NE(from, std::string::npos) << what;
  const double limit = std::stod(what.substr(from + 23));
  CholmodSolver cholmod;
  const double assembled = stability_limit(m, dofs, cholmod);
  ASSERT_TRUE(std::isfinite(assembled));
  EXPECT_NEAR(limit, assembled, 3e-4) << what;
}

} // namespace
