// A static solve of the 3D DLSM through statics/StaticSolve (CHOLMOD): a cubic block between the
// UCS's frictionless platens (the bottom fixed, the top pressed down), its x and z faces free.
// The interior's least-squares strain against the affine theory (Eq. 21-23 with alpha = 15 / d):
// the surface layers have fewer bonds, so a finite block is close to it, not exactly on it.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "solvers/CholmodSolver.hpp"
#include "statics/StaticSolve.hpp"
#include "tests/builders.hpp"
#include "tests/interior_fit.hpp"

using namespace bdem;

namespace {
struct Reading {
  double nu_x, nu_z, E;
  double residual, force_residual;
};

// The block nx x ny x nz between the UCS walls (springs kn), the top moved down by 0.01 m; the
// three rigid motions the frictionless walls leave (x, z and the turn about y) pinned on two
// bottom particles, which selects the rigid motion and changes no strain.
Reading ucs(int nx, int ny, int nz, double r) {
  Model m = test::cubic_dlsm_model(nx, ny, nz, r);
  test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
  const DofMap dofs = test::pressed_cubic_dofs(m, nx, ny, nz);
  CholmodSolver solver("amd");
  const StaticResult s = solve_static(m, dofs, solver);
  const double d = CubicPacking{nx, ny, nz}.diameter, L[3] = {nx * d, ny * d, nz * d};
  const test::InteriorFit f = test::interior_fit(m.particles, s.u, L, s.reactions[1].normal);
  return {f.nu_x, f.nu_z, f.E_fit, s.residual, s.force_residual};
}
} // namespace

// Sizes 6 x 8 x 6 and 10 x 12 x 10. The interior's Poisson's ratio is Eq. 23's to 0.02 and
// 0.01 (r = -0.2: 0.3347, 0.3239, and 0.3205 at 14 x 16 x 14, toward 0.3158; r = 0.2: 0.1907,
// 0.1896, 0.1898 against 0.1905). E_fit = (F / A) / |eyy| averages the stress over the whole
// section, whose surface layers (fewer bonds) are softer: E_fit / E = 1 - c / n with c = 0.66
// (r = 0.2) and 0.70 to 0.76 (r = -0.2) at n = 6, 10 and 14, converging to Eq. 21's E.
TEST(DlsmStatic, APressedBlocksInteriorConvergesToTheAffineTheory) {
  for (const double r : {0.2, -0.2}) {
    const double nu = (1 - r) / (4 + r), E = 15.0 / 20 * 1e9 * (2 + 3 * r) / (3 * (4 + r));
    double nu_error[2];
    for (int s = 0; s < 2; ++s) {
      const int n = s == 0 ? 6 : 10;
      const Reading g = ucs(n, n + 2, n, r);
      std::printf("r %+.2f, %d x %d x %d: nu_x %.5f nu_z %.5f (Eq. 23: %.5f), E_fit / Eq. 21's E "
                  "%.5f\n",
                  r, n, n + 2, n, g.nu_x, g.nu_z, nu, g.E / E);
      EXPECT_LT(g.residual, 1e-10);
      EXPECT_LT(g.force_residual, 1e-10);
      EXPECT_NEAR(g.nu_x, g.nu_z, 1e-9) << "the square block's x and z faces are alike";
      nu_error[s] = std::abs(g.nu_x - nu);
      EXPECT_LT(nu_error[s], s == 0 ? 0.02 : 0.01) << "r " << r << " n " << n;
      EXPECT_GT(n * (1 - g.E / E), 0.6) << "r " << r << " n " << n;
      EXPECT_LT(n * (1 - g.E / E), 0.8) << "r " << r << " n " << n;
    }
    if (r < 0) {
      EXPECT_LT(nu_error[1], 0.5 * nu_error[0]);
    }
  }
}
