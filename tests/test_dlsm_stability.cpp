// Where the DLSM's energy-consistent reading stays stable for negative ks (the paper: "DLSM can
// reproduce stable solution despite the shear stiffness being negative"). The infinite cubic
// lattice, by its Bloch matrix D(k) = sum_delta K(delta) exp(i k . delta) (K(delta) the stiffness
// between a particle and the one at offset delta, read off the centre of a 9^3 block, where every
// cloud involved is full): positive definite for every k != 0 down to the affine bound
// ks/kn = -2/3 (nu = 1/2), where the long waves' shear modulus kn + 1.5 ks vanishes; no short
// wave goes first. A free block loses definiteness earlier, through modes on its surface.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <map>
#include <numbers>
#include <stdexcept>

#include "assembly/assemble_stiffness.hpp"
#include "interactions/dlsm.hpp"
#include "solvers/CholmodSolver.hpp"
#include "statics/StaticSolve.hpp"
#include "tests/builders.hpp"

using namespace bdem;

namespace {
using Offsets = std::map<std::array<int, 3>, Eigen::Matrix3d>;

// K(delta) / kn at ks/kn = r, delta in lattice spacings.
Offsets lattice_row(double r) {
  const int N = 9, c = 4;
  const Model m = test::cubic_dlsm_model(N, N, N, r);
  const DlsmBonds law(m);
  const std::int32_t p = c + N * (c + N * c);
  Offsets K;
  std::vector<std::int32_t> ids(law.max_arity());
  for (std::size_t k = 0; k < law.size(); ++k) {
    const int a = law.particles(k, ids.data());
    const auto at = std::find(ids.begin(), ids.begin() + a, p) - ids.begin();
    if (at == a) continue;
    Eigen::MatrixXd T(3 * a, 3 * a);
    law.tangent(k, T.data());
    for (int q = 0; q < a; ++q) {
      const std::array<int, 3> d = {ids[q] % N - c, ids[q] / N % N - c, ids[q] / (N * N) - c};
      auto it = K.try_emplace(d, Eigen::Matrix3d::Zero()).first;
      it->second += T.block<3, 3>(3 * at, 3 * q) / m.law.kn;
    }
  }
  return K;
}

// The smallest eigenvalue of D(k) / kn, k in units of 1 / d.
double smallest(const Offsets& K, const double k[3]) {
  Eigen::Matrix3cd D = Eigen::Matrix3cd::Zero();
  for (const auto& [d, B] : K)
    D += std::polar(1.0, k[0] * d[0] + k[1] * d[1] + k[2] * d[2]) * B.cast<std::complex<double>>();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3cd>(D).eigenvalues()[0];
}

// min over a grid of the irreducible wedge pi >= kx >= ky >= kz >= 0, k != 0, of
// lambda_min(D(k)) / |k d|^2.
double smallest_over_the_zone(const Offsets& K, int grid) {
  double worst = INFINITY;
  for (int a = 1; a <= grid; ++a)
    for (int b = 0; b <= a; ++b)
      for (int c = 0; c <= b; ++c) {
        const double pi = std::numbers::pi;
        const double k[3] = {pi * a / grid, pi * b / grid, pi * c / grid};
        worst = std::min(worst, smallest(K, k) / (k[0] * k[0] + k[1] * k[1] + k[2] * k[2]));
      }
  return worst;
}

Eigen::MatrixXd free_block_stiffness(int n, double r) {
  const Model m = test::cubic_dlsm_model(n, n, n, r);
  const DofMap dofs = model_unknowns(m);
  StiffnessAssembler a(m, dofs);
  a.assemble();
  const SymmetricMatrix& K = a.matrix();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(K.n, K.n);
  for (long col = 0; col < K.n; ++col)
    for (long k = K.colptr[col]; k < K.colptr[col + 1]; ++k)
      D(K.rowind[k], col) = D(col, K.rowind[k]) = K.values[k] / m.law.kn;
  return D;
}
} // namespace

TEST(DlsmStability, TheInfiniteLatticeIsStableDownToTheAffineBound) {
  const Offsets K0 = lattice_row(0.0), K1 = lattice_row(1.0); // K = K0 + r (K1 - K0)
  const auto at = [&](double r) {
    Offsets K = K0;
    for (auto& [d, B] : K)
      B += r * (K1.at(d) - B);
    return K;
  };
  // Long waves along x: the smallest eigenvalue is the shear modulus's, (kn + 1.5 ks) |k d|^2
  // (Eq. 20's C_1212 = (kn + 1.5 ks) / d per site volume d^3).
  for (const double r : {0.5, 0.0, -0.6}) {
    const double k[3] = {1e-3, 0, 0};
    EXPECT_NEAR(smallest(at(r), k) / 1e-6, 1 + 1.5 * r, 1e-5) << "r " << r;
  }
  // The staggered mode u ~ (-1)^(ix + iy + iz) strains no cloud: only the normal springs hold it.
  const double corner[3] = {std::numbers::pi, std::numbers::pi, std::numbers::pi};
  EXPECT_NEAR(smallest(at(0.5), corner), smallest(at(-0.6), corner), 1e-12);
  for (const double r : {0.5, 0.0, -0.6, -0.66})
    EXPECT_GT(smallest_over_the_zone(at(r), 16), 1e-3) << "r " << r;
  EXPECT_LT(smallest_over_the_zone(at(-0.7), 16), 0.0);
}

// Free n^3 blocks are positive semi-definite with the 6 rigid modes as their null space down to
// ks/kn = -0.551 (n = 3), -0.563 (4), -0.568 (5 and 6), -0.564 (7) (nu by Eq. 23 0.450 to 0.457),
// found by bisection: below, a mode on the surface (faces and edges; 96-100% of it on the outer
// layer) has negative energy. Tested on 4^3 either side of it; and a static solve of a block
// whose free faces are unstable stops (CHOLMOD finds the matrix not positive definite) instead
// of answering.
TEST(DlsmStability, AFreeBlockLosesDefinitenessFirstAtItsSurface) {
  const int n = 4;
  {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(free_block_stiffness(n, -0.55));
    const double top = es.eigenvalues().maxCoeff();
    EXPECT_GT(es.eigenvalues()[0], -1e-12 * top);
    EXPECT_LT(std::abs(es.eigenvalues()[5]), 1e-12 * top);
    EXPECT_GT(es.eigenvalues()[6], 1e-6 * top);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(free_block_stiffness(n, -0.58));
  ASSERT_LT(es.eigenvalues()[0], -1e-6 * es.eigenvalues().maxCoeff());
  double outer = 0;
  for (int p = 0; p < n * n * n; ++p) {
    const int ix = p % n, iy = p / n % n, iz = p / (n * n);
    if (std::min({ix, n - 1 - ix, iy, n - 1 - iy, iz, n - 1 - iz}) == 0)
      outer += es.eigenvectors().col(0).segment<3>(3 * p).squaredNorm();
  }
  EXPECT_GT(outer, 0.9);

  Model m = test::cubic_dlsm_model(4, 6, 4, -0.6);
  test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
  const DofMap dofs = test::pressed_cubic_dofs(m, 4, 6, 4);
  CholmodSolver solver("amd");
  EXPECT_THROW(solve_static(m, dofs, solver), std::runtime_error);
}
