// The DLSM's pair reading of Eq. 28 (BondLawParams::dlsm_shear = Pair: the shear force ks u_s on
// the bond's two particles only; interactions/dlsm) against the energy-consistent reading: its
// tangent is the gradient of its action and is not symmetric, rigid motions move no force, a
// uniform strain balances one layer below the surface too, the two readings coincide at ks = 0,
// share the interior's long-wave tensor (Eq. 20), and a pressed block solved by UMFPACK
// (statics/nonsymmetric_solve, assembly/assemble_general). UMFPACK and CHOLMOD agree on the
// energy reading; the symmetric assemblies refuse the pair reading.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "assembly/BlockRows.hpp"
#include "assembly/assemble_general.hpp"
#include "assembly/assemble_stiffness.hpp"
#include "drivers/build_model.hpp"
#include "interactions/dlsm.hpp"
#include "io/CaseFile.hpp"
#include "solvers/CholmodSolver.hpp"
#include "statics/StaticSolve.hpp"
#include "statics/nonsymmetric_solve.hpp"
#include "tests/builders.hpp"
#include "tests/dlsm_fixtures.hpp"
#include "tests/interior_fit.hpp"

using namespace bdem;
using test::dense;
using test::internal_force;
using test::kRotation;
using test::kShift;
using test::kStrain;

namespace {
Model block(int nx, int ny, int nz, double r, DlsmShear reading) {
  Model m = test::cubic_dlsm_model(nx, ny, nz, r);
  m.law.dlsm_shear = reading;
  return m;
}

// Layers between particle p and the surface of an nx x ny x nz block (0: on it).
int depth(std::size_t p, int nx, int ny, int nz) {
  const int ix = static_cast<int>(p % nx), iy = static_cast<int>(p / nx % ny),
            iz = static_cast<int>(p / (static_cast<std::size_t>(nx) * ny));
  return std::min({ix, nx - 1 - ix, iy, ny - 1 - iy, iz, nz - 1 - iz});
}

Eigen::MatrixXd general(const Model& m) {
  return dense(assemble_general(m, model_unknowns(m)));
}

const double kBondForce = 1e9 * 1e-3 * 20; // kn |E| d
} // namespace

// Per bond at a random state: the tangent is the finite-difference gradient of the action (which
// is linear, so the difference is exact to round-off), has rows at i and j only, and is not
// symmetric; the assembled K times u is the sum of the actions.
TEST(DlsmPair, TheTangentIsTheGradientOfTheAction) {
  const Model m = block(4, 4, 3, -0.2, DlsmShear::Pair);
  const DlsmBonds law(m);
  EXPECT_FALSE(law.symmetric());
  const std::size_t nu = 3 * m.particles.size();
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> U(-0.02, 0.02);
  std::vector<double> u(nu), v(nu);
  for (std::size_t c = 0; c < nu; ++c)
    u[c] = U(gen), v[c] = U(gen);
  std::vector<std::int32_t> ids(law.max_arity());
  double worst_asymmetry = INFINITY;
  for (std::size_t k = 0; k < law.size(); ++k) {
    const int a = law.particles(k, ids.data()), ld = 3 * a;
    Eigen::MatrixXd K(ld, ld);
    law.tangent(k, K.data());
    const double Kmax = K.cwiseAbs().maxCoeff();
    worst_asymmetry = std::min(worst_asymmetry, (K - K.transpose()).norm() / K.norm());
    const auto gather = [&](const std::vector<double>& full) {
      Eigen::VectorXd x(ld);
      for (int q = 0; q < a; ++q)
        for (int c = 0; c < 3; ++c)
          x[3 * q + c] = full[3 * static_cast<std::size_t>(ids[q]) + c];
      return x;
    };
    const auto action = [&](const std::vector<double>& at) {
      std::vector<double> r(nu, 0.0);
      law.add_internal_force(k, at.data(), r.data());
      return r;
    };
    const double h = 0.1;
    std::vector<double> up(nu), um(nu);
    for (std::size_t c = 0; c < nu; ++c)
      up[c] = u[c] + h * v[c], um[c] = u[c] - h * v[c];
    const Eigen::VectorXd fd = (gather(action(up)) - gather(action(um))) / (2 * h);
    EXPECT_LT((fd - K * gather(v)).cwiseAbs().maxCoeff(), 1e-8 * Kmax * 0.02) << "bond " << k;
    EXPECT_LT((gather(action(u)) - K * gather(u)).cwiseAbs().maxCoeff(), 1e-8 * Kmax * 0.02);
    for (int q = 0; q < a; ++q)
      if (ids[q] != m.bonds.i[k] && ids[q] != m.bonds.j[k]) {
        EXPECT_EQ(K.middleRows(3 * q, 3).cwiseAbs().maxCoeff(), 0.0) << "bond " << k;
      }
  }
  std::printf("pair reading, r -0.2: per bond ||K - K^T|| / ||K|| >= %.3f\n", worst_asymmetry);
  EXPECT_GT(worst_asymmetry, 0.02);
  const SparseMatrix K = assemble_general(m, model_unknowns(m));
  const std::vector<double> Ku = K.multiply(u), f = internal_force(law, u);
  double err = 0, top = 0;
  for (std::size_t c = 0; c < nu; ++c)
    err = std::max(err, std::abs(Ku[c] - f[c])), top = std::max(top, std::abs(f[c]));
  EXPECT_LT(err, 1e-12 * top);
}

// The assembled K of a free 4^3 block: its asymmetry ||K - K^T||_F / ||K||_F (printed: 0.029,
// 0.032 and 0.068 at ks/kn = 0.2, -0.2, 0.5; the symmetric normal springs carry most of K's
// norm), zero at ks = 0, where it equals the energy reading's;
// the energy reading's general K is its symmetric assembly's, both triangles.
TEST(DlsmPair, ItsStiffnessIsNotSymmetricAndAtZeroShearIsTheEnergyReadings) {
  for (const double r : {0.2, -0.2, 0.5}) {
    const Model m = block(4, 4, 4, r, DlsmShear::Pair);
    const SparseMatrix K = assemble_general(m, model_unknowns(m));
    std::printf("pair reading 4^3, r %+.1f: ||K - K^T|| / ||K|| = %.4f\n", r, K.asymmetry());
    EXPECT_GT(K.asymmetry(), 0.01) << "r " << r;
    const Model e = block(4, 4, 4, r, DlsmShear::Energy);
    const DofMap dofs = model_unknowns(e);
    StiffnessAssembler a(e, dofs);
    a.assemble();
    const Eigen::MatrixXd Ke = general(e);
    EXPECT_LT((Ke - dense(SparseMatrix::from_symmetric(a.matrix()))).cwiseAbs().maxCoeff(),
              1e-12 * Ke.cwiseAbs().maxCoeff());
    EXPECT_LT(assemble_general(e, dofs).asymmetry(), 1e-14);
  }
  const Model p0 = block(3, 4, 3, 0.0, DlsmShear::Pair),
              e0 = block(3, 4, 3, 0.0, DlsmShear::Energy);
  EXPECT_TRUE(DlsmBonds(p0).symmetric());
  const Eigen::MatrixXd Kp = general(p0), Ke = general(e0);
  EXPECT_LT((Kp - Ke).cwiseAbs().maxCoeff(), 1e-12 * Ke.cwiseAbs().maxCoeff());
}

// Rigid motions: no force on any particle, K m = 0 for the 6 modes of a free block, and (the
// pair's shear forces carry no moment) the forces of a strain have a net moment, which the
// energy reading's do not.
TEST(DlsmPair, RigidMotionsMoveNoForce) {
  const Model m = block(5, 4, 3, 0.3, DlsmShear::Pair);
  const DlsmBonds law(m);
  const auto f = internal_force(law, test::affine_field(m.particles, kRotation, kShift));
  EXPECT_LT(Eigen::Map<const Eigen::VectorXd>(f.data(), f.size()).cwiseAbs().maxCoeff(),
            1e-10 * kBondForce);
  for (const double r : {0.3, -0.3}) {
    const Model s = block(3, 3, 3, r, DlsmShear::Pair);
    const Particles& P = s.particles;
    const Eigen::MatrixXd K = general(s);
    const auto modes = rigid_body_modes(s.layout, {P.x.data(), P.y.data(), P.z.data()}, P.size());
    ASSERT_EQ(modes.size(), 6u);
    for (const auto& mode : modes) {
      const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(mode.data(), K.rows());
      EXPECT_LT((K * v).cwiseAbs().maxCoeff(), 1e-12 * K.cwiseAbs().maxCoeff() * 40) << "r " << r;
    }
    // Translations (modes 0-2) are in the left null space (each bond's pair of forces sums to
    // zero), the rotations (3-5) are not: the pair's shear couple is unbalanced.
    for (int k = 0; k < 6; ++k) {
      const Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(modes[k].data(), K.rows());
      const double left = (w.transpose() * K).cwiseAbs().maxCoeff() / K.cwiseAbs().maxCoeff();
      if (k < 3) {
        EXPECT_LT(left, 1e-12 * 40) << "mode " << k;
      } else {
        EXPECT_GT(left, 1e-3) << "mode " << k;
      }
    }
  }
}

// The patch test: under u = E x + t every particle with all 18 bonds balances, one layer deep
// included (each particle's force is the sum over its own bonds of an odd function of the bond's
// direction), where the energy reading leaves a net force at ks != 0; the surface particles'
// forces (the traction) of the two readings, printed.
TEST(DlsmPair, AUniformStrainBalancesOneLayerBelowTheSurface) {
  const int nx = 6, ny = 5, nz = 7;
  for (const double r : {0.3, -0.3}) {
    const Model p = block(nx, ny, nz, r, DlsmShear::Pair),
                e = block(nx, ny, nz, r, DlsmShear::Energy);
    const auto u = test::affine_field(p.particles, kStrain, kShift);
    const auto fp = internal_force(DlsmBonds(p), u), fe = internal_force(DlsmBonds(e), u);
    double one_layer[2] = {0, 0}, surface[2] = {0, 0}, surface_diff = 0;
    for (std::size_t q = 0; q < p.particles.size(); ++q) {
      const int layer = depth(q, nx, ny, nz);
      const Eigen::Vector3d a(&fp[3 * q]), b(&fe[3 * q]);
      if (layer >= 1) {
        EXPECT_LT(a.cwiseAbs().maxCoeff(), 1e-10 * kBondForce) << "particle " << q;
      }
      if (layer == 1)
        one_layer[0] = std::max(one_layer[0], a.norm()),
        one_layer[1] = std::max(one_layer[1], b.norm());
      if (layer == 0) {
        surface[0] = std::max(surface[0], a.norm()), surface[1] = std::max(surface[1], b.norm());
        surface_diff = std::max(surface_diff, (a - b).norm());
      }
    }
    std::printf("r %+.1f, |net force| / (kn |E| d): one layer deep pair %.2g energy %.3f; surface "
                "max pair %.3f energy %.3f, largest difference %.3f\n",
                r, one_layer[0] / kBondForce, one_layer[1] / kBondForce, surface[0] / kBondForce,
                surface[1] / kBondForce, surface_diff / kBondForce);
    EXPECT_GT(one_layer[1], 1e-3 * kBondForce);
    // The sum of all forces vanishes in both readings (global equilibrium of internal forces).
    Eigen::Vector3d sp = Eigen::Vector3d::Zero(), se = Eigen::Vector3d::Zero();
    for (std::size_t q = 0; q < p.particles.size(); ++q)
      sp += Eigen::Vector3d(&fp[3 * q]), se += Eigen::Vector3d(&fe[3 * q]);
    EXPECT_LT(sp.norm(), 1e-9 * kBondForce);
    EXPECT_LT(se.norm(), 1e-9 * kBondForce);
  }
}

namespace {
// -1/2 sum_delta K(delta) (n . delta)^2 per site volume, K(delta) the centre row of a 9^3 block
// (delta in metres): the long-wave acoustic tensor, which the continuum's C_ijkl n_j n_l is.
Eigen::Matrix3d long_wave_tensor(double r, DlsmShear reading, const Eigen::Vector3d& n) {
  const int N = 9, c = 4;
  const double d = 20;
  const Model m = block(N, N, N, r, reading);
  const DlsmBonds law(m);
  const std::int32_t p = c + N * (c + N * c);
  std::vector<std::int32_t> ids(law.max_arity());
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d first = Eigen::Matrix3d::Zero(); // sum K(delta) delta_x: zero
  for (std::size_t k = 0; k < law.size(); ++k) {
    const int a = law.particles(k, ids.data());
    const auto at = std::find(ids.begin(), ids.begin() + a, p) - ids.begin();
    if (at == a) continue;
    Eigen::MatrixXd T(3 * a, 3 * a);
    law.tangent(k, T.data());
    for (int q = 0; q < a; ++q) {
      const Eigen::Vector3d delta(d * (ids[q] % N - c), d * (ids[q] / N % N - c),
                                  d * (ids[q] / (N * N) - c));
      G -= 0.5 * T.block<3, 3>(3 * at, 3 * q) * std::pow(n.dot(delta), 2);
      first += T.block<3, 3>(3 * at, 3 * q) * delta[0];
    }
  }
  EXPECT_LT(first.cwiseAbs().maxCoeff(), 1e-9 * m.law.kn * d);
  return G / (d * d * d);
}
} // namespace

// The interior's elasticity is the same in both readings: Eq. 20's C (alpha = 15 / d), read off
// the long waves of the centre of a 9^3 block along several directions.
TEST(DlsmPair, TheInteriorsTensorIsEq20InBothReadings) {
  const double kn = 1e9, d = 20;
  for (const double r : {0.2, -0.2}) {
    const double ks = r * kn, lambda = (kn - ks) / d, mu = (kn + 1.5 * ks) / d;
    const double c11 = (3 * kn + 2 * ks) / d; // = lambda + 2 mu: isotropic
    ASSERT_NEAR(c11, lambda + 2 * mu, 1e-6);
    for (const Eigen::Vector3d& n :
         {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1, 0).normalized(),
          Eigen::Vector3d(1, 2, 3).normalized(), Eigen::Vector3d(-2, 1, 0.5).normalized()}) {
      const Eigen::Matrix3d eq20 =
          mu * Eigen::Matrix3d::Identity() + (lambda + mu) * n * n.transpose();
      for (const DlsmShear reading : {DlsmShear::Energy, DlsmShear::Pair}) {
        const Eigen::Matrix3d G = long_wave_tensor(r, reading, n);
        EXPECT_LT((G - eq20).cwiseAbs().maxCoeff(), 1e-9 * c11)
            << "r " << r << (reading == DlsmShear::Pair ? " pair" : " energy") << "\n"
            << G << "\n"
            << eq20;
      }
    }
  }
}

namespace {
struct Reading {
  double nu_x, nu_z, E;
  double residual, force_residual;
  std::vector<double> u;
};

// test_dlsm_static's pressed block: n x (n + 2) x n between the UCS platens, the top moved down
// 0.01 m, three rigid motions pinned on two bottom particles; the interior's fitted gradient.
Reading ucs(int n, double r, DlsmShear reading, bool umfpack) {
  const int nx = n, ny = n + 2, nz = n;
  Model m = block(nx, ny, nz, r, reading);
  test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
  const DofMap dofs = test::pressed_cubic_dofs(m, nx, ny, nz);
  StaticResult s;
  if (umfpack) {
    UmfpackSolver solver;
    s = solve_static_nonsymmetric(m, dofs, solver);
  } else {
    CholmodSolver solver("amd");
    s = solve_static(m, dofs, solver);
  }
  const double d = CubicPacking{nx, ny, nz}.diameter, L[3] = {nx * d, ny * d, nz * d};
  const test::InteriorFit f = test::interior_fit(m.particles, s.u, L, s.reactions[1].normal);
  return {f.nu_x, f.nu_z, f.E_fit, s.residual, s.force_residual, s.u};
}
} // namespace

// UMFPACK (through assemble_general) and CHOLMOD (through StiffnessAssembler) give the energy
// reading's pressed block the same answer; the symmetric paths refuse the pair reading.
TEST(DlsmPair, UmfpackAndCholmodAgreeOnTheEnergyReading) {
  const Reading lu = ucs(6, -0.2, DlsmShear::Energy, true);
  const Reading ch = ucs(6, -0.2, DlsmShear::Energy, false);
  double du = 0, top = 0;
  for (std::size_t k = 0; k < lu.u.size(); ++k)
    du = std::max(du, std::abs(lu.u[k] - ch.u[k])), top = std::max(top, std::abs(ch.u[k]));
  EXPECT_LT(du, 1e-10 * top);
  EXPECT_LT(lu.force_residual, 1e-10);
  EXPECT_NEAR(lu.nu_x, ch.nu_x, 1e-10);

  Model m = block(3, 3, 3, 0.2, DlsmShear::Pair);
  const DofMap dofs = model_unknowns(m);
  EXPECT_THROW((StiffnessAssembler{m, dofs}), std::invalid_argument);
  EXPECT_THROW((BlockRowAssembler{m, dofs}), std::invalid_argument);
  test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
  CholmodSolver solver("amd");
  EXPECT_THROW(solve_static(m, dofs, solver), std::invalid_argument);
}

// Both readings of the pressed block, n = 6 and 10, ks/kn = +-0.2: the pair reading's answer is
// checked by the true residual of its action, and its interior converges to the same Eq. 23
// (docs/dlsm.md has the table).
TEST(DlsmPair, APressedBlockInBothReadings) {
  for (const double r : {0.2, -0.2}) {
    const double nu = (1 - r) / (4 + r), E = 15.0 / 20 * 1e9 * (2 + 3 * r) / (3 * (4 + r));
    for (const int n : {6, 10}) {
      const Reading e = ucs(n, r, DlsmShear::Energy, false);
      const Reading p = ucs(n, r, DlsmShear::Pair, true);
      std::printf("r %+.1f n %2d: nu_x energy %.5f pair %.5f (Eq. 23 %.5f); E_fit / E energy "
                  "%.4f pair %.4f\n",
                  r, n, e.nu_x, p.nu_x, nu, e.E / E, p.E / E);
      EXPECT_LT(p.residual, 1e-10);
      EXPECT_LT(p.force_residual, 1e-10);
      EXPECT_NEAR(p.nu_x, p.nu_z, 1e-9);
      EXPECT_LT(std::abs(p.nu_x - nu), n == 6 ? 0.03 : 0.015) << "r " << r << " n " << n;
      EXPECT_GT(p.E / E, 0.8) << "r " << r << " n " << n;
      EXPECT_LT(p.E / E, 1.0) << "r " << r << " n " << n;
    }
  }
}

namespace {
// The eigenvalues of a free n^3 block's K / kn (general: either reading) other than the 6 rigid
// modes' zeros: K M = 0 for the modes M, so in a basis [M, Q] (Q orthonormal, orthogonal to M)
// K is block upper triangular and the rest of its spectrum is that of Q^T K Q.
Eigen::VectorXcd deforming_spectrum(int n, double r, DlsmShear reading) {
  const Model m = block(n, n, n, r, reading);
  const Eigen::MatrixXd K = general(m) / m.law.kn;
  const Particles& P = m.particles;
  const auto modes = rigid_body_modes(m.layout, {P.x.data(), P.y.data(), P.z.data()}, P.size());
  Eigen::MatrixXd M(K.rows(), 6);
  for (int k = 0; k < 6; ++k)
    M.col(k) = Eigen::Map<const Eigen::VectorXd>(modes[k].data(), K.rows());
  const Eigen::MatrixXd H = Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ();
  const Eigen::MatrixXd Q = H.rightCols(K.rows() - 6);
  return Eigen::EigenSolver<Eigen::MatrixXd>(Q.transpose() * K * Q, false).eigenvalues();
}

double smallest_real_part(int n, double r, DlsmShear reading) {
  return deforming_spectrum(n, r, reading).real().minCoeff();
}
} // namespace

// Stability for negative ks: a free block's deforming eigenvalues keep positive real parts down
// to ks/kn = -0.559 (n = 3, 4), -0.546 (5), -0.543 (6) in the pair reading (bisection below; the
// energy reading's -0.551 to -0.568 measured the same way beside it): checked on 4^3 either
// side, the eigenvalue that crosses is real.
TEST(DlsmPair, AFreeBlocksSpectrumLeavesTheRightHalfPlaneNearTheEnergyReadingsBound) {
  for (const double r : {0.3, -0.2, -0.55}) {
    EXPECT_GT(smallest_real_part(4, r, DlsmShear::Pair), 1e-5) << "r " << r;
  }
  const Eigen::VectorXcd ev = deforming_spectrum(4, -0.57, DlsmShear::Pair);
  Eigen::Index at;
  EXPECT_LT(ev.real().minCoeff(&at), -1e-4);
  EXPECT_EQ(ev[at].imag(), 0.0);
}

// Measured once (--gtest_also_run_disabled_tests): for n = 3..6 the ks/kn at which a deforming
// eigenvalue's real part first becomes negative, by bisection, in both readings.
TEST(DlsmPair, DISABLED_MeasureTheStabilityBound) {
  // Bisection assumes one crossing: a scan of 4^3 (pair) from 0 to -0.6 says where it changes.
  for (double r = 0, was = 1; r > -0.6; r -= 0.005) {
    const double now = smallest_real_part(4, r, DlsmShear::Pair);
    if ((now > 0) != (was > 0)) std::printf("4^3 pair: the sign changes at ks/kn = %.3f\n", r);
    was = now;
  }
  for (const DlsmShear reading : {DlsmShear::Pair, DlsmShear::Energy})
    for (int n = 3; n <= 6; ++n) {
      double lo = -0.99, hi = 0.0; // stable at hi
      if (smallest_real_part(n, lo, reading) > 0) {
        std::printf("%s n %d: stable down to %.2f\n",
                    reading == DlsmShear::Pair ? "pair" : "energy", n, lo);
        continue;
      }
      while (hi - lo > 1e-3) {
        const double mid = 0.5 * (lo + hi);
        (smallest_real_part(n, mid, reading) > 0 ? hi : lo) = mid;
      }
      const Eigen::VectorXcd ev = deforming_spectrum(n, lo, reading);
      Eigen::Index at;
      ev.real().minCoeff(&at);
      std::printf("%s n %d: bound ks/kn = %.4f (the first eigenvalue past it %.3g %+.3gi)\n",
                  reading == DlsmShear::Pair ? "pair" : "energy", n, 0.5 * (lo + hi), ev[at].real(),
                  ev[at].imag());
    }
}

// The case key: bonds.dlsm_shear is read, written back by to_toml (for the dlsm, or when not the
// default), refused for another law by bond_law_params, naming the key (which maps it to the
// law's dlsm_shear once case files have a 3D packing); a choice it lacks is refused by the reader.
TEST(DlsmPair, TheCaseKeyNamesTheReading) {
  const CaseConfig pair =
      parse_case("[bonds]\nlaw = \"dlsm\"\ndlsm_shear = \"pair\"\n", "pair.toml");
  EXPECT_EQ(pair.bonds.dlsm_shear, "pair");
  EXPECT_EQ(parse_case(to_toml(pair), "again").bonds.dlsm_shear, "pair");
  EXPECT_NE(to_toml(pair).find("dlsm_shear = \"pair\""), std::string::npos);
  EXPECT_EQ(to_toml(parse_case("", "default.toml")).find("dlsm_shear"), std::string::npos);
  try {
    bond_law_params(parse_case("[bonds]\ndlsm_shear = \"pair\"\n", "disk.toml").bonds);
    ADD_FAILURE() << "the bonded disk took bonds.dlsm_shear";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("bonds.dlsm_shear"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_case("[bonds]\nlaw = \"dlsm\"\ndlsm_shear = \"literal\"\n", "bad.toml"),
               CaseError);
  EXPECT_EQ(bond_law_params(pair.bonds).dlsm_shear, DlsmShear::Pair);
}
