// The 3D DLSM (bonds.law = "dlsm", interactions/dlsm), energy-consistent reading, on cubic
// blocks (model/CubicPacking): patch tests (a uniform strain is reproduced at every particle; a
// rigid motion strains nothing and moves no force), the tangent against the action and the action
// against the energy, the assembled stiffness (tuples of up to 30 particles) against the action
// and, without shear, against a central spring network built here, and the energy of a uniform
// strain against the affine theory (Eq. 20 with alpha = 15 / d, Eq. 23).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "assembly/assemble_stiffness.hpp"
#include "drivers/run_case.hpp"
#include "interactions/dlsm.hpp"
#include "interactions/law_registry.hpp"
#include "statics/StaticSolve.hpp"
#include "tests/builders.hpp"
#include "tests/dlsm_fixtures.hpp"

using namespace bdem;
using test::dense;
using test::internal_force;
using test::kRotation;
using test::kShift;
using test::kStrain;

namespace {
struct Block {
  int nx, ny, nz;
  Model m;
  Block(int x, int y, int z, double r)
      : nx(x), ny(y), nz(z), m(test::cubic_dlsm_model(x, y, z, r)) {}
  /// Layers between particle p and the block's surface (0: on a face, edge or corner).
  int depth(std::size_t p) const {
    const int ix = static_cast<int>(p % nx), iy = static_cast<int>(p / nx % ny),
              iz = static_cast<int>(p / (static_cast<std::size_t>(nx) * ny));
    return std::min({ix, nx - 1 - ix, iy, ny - 1 - iy, iz, nz - 1 - iz});
  }
  /// u = t + H x at every particle.
  std::vector<double> affine(const double H[9], const double t[3]) const {
    return test::affine_field(m.particles, H, t);
  }
};

double max_abs(const std::vector<double>& v) {
  double s = 0;
  for (double a : v)
    s = std::max(s, std::abs(a));
  return s;
}

Eigen::MatrixXd assembled(const Model& m) {
  const DofMap dofs = model_unknowns(m);
  StiffnessAssembler a(m, dofs);
  a.assemble();
  return dense(a.matrix());
}

} // namespace

// (a) A uniform strain u = E x + t: every particle's local strain is E, faces, edges and corners
// included, and every bond's shear displacement is Eq. 27's l (I - n n^T) E n. The net internal
// force vanishes on every particle two or more layers deep. One layer deep it does not when
// ks != 0: the energy-consistent shear force on a particle comes from the clouds of its
// neighbours, and a surface neighbour's cloud (fewer bonds, an anisotropic fit) is unlike the
// interior's, so the uniform strain is not an equilibrium there. The normal springs alone (ks = 0)
// balance at every particle that has all 18 bonds.
TEST(Dlsm, AUniformStrainIsReproducedAtEveryParticle) {
  for (const double r : {0.3, 0.0}) {
    const Block b(6, 5, 7, r);
    const DlsmBonds law(b.m);
    const std::vector<double> u = b.affine(kStrain, kShift);
    for (std::size_t p = 0; p < b.m.particles.size(); ++p) {
      double eps[9];
      law.local_strain(p, u.data(), eps);
      for (int c = 0; c < 9; ++c)
        ASSERT_NEAR(eps[c], kStrain[c], 1e-12) << "particle " << p << " depth " << b.depth(p);
    }
    const Bonds& B = b.m.bonds;
    for (std::size_t k = 0; k < B.size(); ++k) {
      const double n[3] = {B.nx[k], B.ny[k], B.nz[k]}, l = B.length[k];
      double En[3], nEn = 0, us[3];
      for (int a = 0; a < 3; ++a) {
        En[a] = kStrain[3 * a] * n[0] + kStrain[3 * a + 1] * n[1] + kStrain[3 * a + 2] * n[2];
        nEn += n[a] * En[a];
      }
      law.shear_displacement(k, u.data(), us);
      for (int a = 0; a < 3; ++a)
        ASSERT_NEAR(us[a], l * (En[a] - nEn * n[a]), 1e-12 * l) << "bond " << k;
      ASSERT_NEAR(law.normal_displacement(k, u.data()), l * nEn, 1e-12 * l) << "bond " << k;
    }
    const std::vector<double> f = internal_force(law, u);
    const double scale = b.m.law.kn * 1e-3 * 20; // a bond force
    double one_layer = 0;
    for (std::size_t p = 0; p < b.m.particles.size(); ++p)
      for (int a = 0; a < 3; ++a) {
        if (b.depth(p) >= 2 || (r == 0 && b.depth(p) == 1)) {
          EXPECT_LT(std::abs(f[3 * p + a]), 1e-10 * scale) << "particle " << p << " r " << r;
        }
        if (b.depth(p) == 1) one_layer = std::max(one_layer, std::abs(f[3 * p + a]));
      }
    std::printf("r %.1f: largest net force one layer deep %.3g bond forces\n", r,
                one_layer / scale);
    if (r != 0) {
      EXPECT_GT(one_layer, 1e-3 * scale) << "one layer deep: " << one_layer / scale;
    }
  }
}

// (b) A (small-strain) rigid motion u = W x + t, W skew: no strain at any particle, no normal
// or shear displacement in any bond, no force on any particle; and the assembled stiffness of a
// free block annihilates the six rigid-body modes, which span its whole null space.
TEST(Dlsm, RigidMotionsStrainNothingAndMoveNoForce) {
  const Block b(5, 4, 3, 0.3);
  const DlsmBonds law(b.m);
  const std::vector<double> u = b.affine(kRotation, kShift);
  for (std::size_t p = 0; p < b.m.particles.size(); ++p) {
    double eps[9];
    law.local_strain(p, u.data(), eps);
    for (int c = 0; c < 9; ++c)
      ASSERT_NEAR(eps[c], 0, 1e-15) << "particle " << p;
  }
  for (std::size_t k = 0; k < b.m.bonds.size(); ++k) {
    double us[3];
    law.shear_displacement(k, u.data(), us);
    EXPECT_LT(std::abs(law.normal_displacement(k, u.data())), 1e-13);
    EXPECT_LT(std::hypot(us[0], us[1], us[2]), 1e-13);
  }
  EXPECT_LT(max_abs(internal_force(law, u)), 1e-10 * b.m.law.kn * 1e-3 * 20);

  for (const double r : {0.3, 0.0, 1.0}) {
    const Block s(3, 3, 3, r);
    const Particles& P = s.m.particles;
    const Eigen::MatrixXd K = assembled(s.m);
    ASSERT_EQ(K.rows(), 81);
    const auto modes = rigid_body_modes(s.m.layout, {P.x.data(), P.y.data(), P.z.data()}, P.size());
    ASSERT_EQ(modes.size(), 6u);
    for (const auto& mode : modes) {
      const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(mode.data(), K.rows());
      EXPECT_LT((K * v).cwiseAbs().maxCoeff(), 1e-12 * K.cwiseAbs().maxCoeff() * 40) << "r " << r;
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(K);
    int zero = 0;
    for (long k = 0; k < K.rows(); ++k)
      zero += es.eigenvalues()[k] < 1e-10 * es.eigenvalues().maxCoeff();
    EXPECT_EQ(zero, 6) << "r " << r;
  }
}

// (c) Per bond: the tangent (a tuple of up to 30 particles) is symmetric and is the finite-
// difference gradient of the action, and the action is the finite-difference gradient of the
// energy, at a random state; the energy is 1/2 u.K u. The assembled matrix times a vector is the
// sum of the actions.
TEST(Dlsm, TangentActionAndEnergyAgree) {
  EXPECT_EQ(DlsmBonds(Block(5, 5, 5, 0.2).m).max_arity(), 30); // two full clouds across a diagonal
  const Block b(4, 4, 3, -0.2);
  const DlsmBonds law(b.m);
  const std::size_t nu = 3 * b.m.particles.size();
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(-0.02, 0.02); // metres, on 20 m spheres
  std::vector<double> u(nu), v(nu);
  for (std::size_t c = 0; c < nu; ++c)
    u[c] = U(gen), v[c] = U(gen);
  std::vector<std::int32_t> ids(law.max_arity());
  const double h = 0.1, he = 1e-4; // the action is linear, the energy quadratic: both exact
  for (std::size_t k = 0; k < law.size(); ++k) {
    const int a = law.particles(k, ids.data()), ld = 3 * a;
    ASSERT_TRUE(std::is_sorted(ids.begin(), ids.begin() + a));
    Eigen::MatrixXd K(ld, ld);
    law.tangent(k, K.data());
    const double Kmax = K.cwiseAbs().maxCoeff();
    ASSERT_LT((K - K.transpose()).cwiseAbs().maxCoeff(), 1e-14 * Kmax) << "bond " << k;
    // The tuple's part of full vectors.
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
    std::vector<double> up(nu), um(nu);
    for (std::size_t c = 0; c < nu; ++c)
      up[c] = u[c] + h * v[c], um[c] = u[c] - h * v[c];
    const Eigen::VectorXd fd = (gather(action(up)) - gather(action(um))) / (2 * h);
    const Eigen::VectorXd Kv = K * gather(v);
    EXPECT_LT((fd - Kv).cwiseAbs().maxCoeff(), 1e-8 * Kmax * 0.02) << "bond " << k;
    // Nothing outside the tuple moves.
    const std::vector<double> f = action(u);
    double outside = 0;
    for (std::size_t c = 0; c < nu; ++c)
      if (!std::binary_search(ids.begin(), ids.begin() + a, static_cast<std::int32_t>(c / 3)))
        outside = std::max(outside, std::abs(f[c]));
    EXPECT_EQ(outside, 0.0) << "bond " << k;
    const Eigen::VectorXd fu = gather(f), uu = gather(u);
    const double quadratic = 0.5 * uu.dot(K * uu);
    EXPECT_NEAR(law.energy(k, u.data()), quadratic, 1e-12 * Kmax * 4e-4 + 1e-12 * quadratic);
    for (int q = 0; q < a; ++q)
      for (int c = 0; c < 3; ++c) {
        const std::size_t at = 3 * static_cast<std::size_t>(ids[q]) + c;
        std::vector<double> ep = u, em = u;
        ep[at] += he, em[at] -= he;
        const double dE = (law.energy(k, ep.data()) - law.energy(k, em.data())) / (2 * he);
        EXPECT_NEAR(dE, fu[3 * q + c], 1e-8 * Kmax * 0.02)
            << "bond " << k << " particle " << ids[q];
      }
  }
  const Eigen::MatrixXd K = assembled(b.m);
  const Eigen::VectorXd Ku = K * Eigen::Map<const Eigen::VectorXd>(u.data(), nu);
  const std::vector<double> f = internal_force(law, u);
  EXPECT_LT((Ku - Eigen::Map<const Eigen::VectorXd>(f.data(), nu)).cwiseAbs().maxCoeff(),
            1e-12 * K.cwiseAbs().maxCoeff());
}

// (d) Without shear (ks = 0) the DLSM is a central spring network: its assembled K equals the sum
// of kn n n^T over the bonds, built here without the law.
TEST(Dlsm, WithoutShearItIsTheCentralSpringNetwork) {
  const Block b(3, 4, 3, 0.0);
  const Eigen::MatrixXd K = assembled(b.m);
  const Bonds& B = b.m.bonds;
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(K.rows(), K.cols());
  for (std::size_t k = 0; k < B.size(); ++k) {
    const Eigen::Vector3d n(B.nx[k], B.ny[k], B.nz[k]);
    const Eigen::Matrix3d A = b.m.law.kn * n * n.transpose();
    const long i = 3 * B.i[k], j = 3 * B.j[k];
    S.block<3, 3>(i, i) += A, S.block<3, 3>(j, j) += A;
    S.block<3, 3>(i, j) -= A, S.block<3, 3>(j, i) -= A;
  }
  EXPECT_LT((K - S).cwiseAbs().maxCoeff(), 1e-12 * S.cwiseAbs().maxCoeff());
}

// (e) The affine theory: under a uniform strain the bonds of one lattice site (its 18, each shared
// with its other end, so halved) hold the energy density 1/2 eps:C:eps per site volume d^3, with C
// Eq. 20's tensor for alpha = 15 / d (CubicPacking's derivation), for positive, zero and negative
// ks. The tensor read back from the DLSM's energies (by polarisation) gives Eq. 23's Poisson's
// ratio and the Young's modulus of Eq. 21.
TEST(Dlsm, TheEnergyOfAUniformStrainIsTheAffineTheorys) {
  const int pair[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {0, 2}}; // Eq. 19's order
  for (const double r : {0.5, 0.2, 0.0, -0.3}) {
    const Block b(5, 5, 5, r);
    const DlsmBonds law(b.m);
    const double kn = b.m.law.kn, ks = b.m.law.ks, d = 20, alpha = 15 / d;
    const std::int32_t site = 2 + 5 * (2 + 5 * 2);
    // The energy per volume of the strain with Voigt components e (engineering shears).
    const auto density = [&](const double e[6]) {
      double E[9] = {};
      for (int I = 0; I < 6; ++I) {
        const int i = pair[I][0], j = pair[I][1];
        const double v = I < 3 ? e[I] : 0.5 * e[I];
        E[3 * i + j] = v, E[3 * j + i] = v;
      }
      const std::vector<double> u = b.affine(E, kShift);
      double w = 0;
      for (std::size_t k = 0; k < law.size(); ++k)
        if (b.m.bonds.i[k] == site || b.m.bonds.j[k] == site) w += 0.5 * law.energy(k, u.data());
      return w / (d * d * d);
    };
    Eigen::Matrix<double, 6, 6> eq20 = Eigen::Matrix<double, 6, 6>::Zero(), read;
    for (int I = 0; I < 3; ++I) {
      for (int J = 0; J < 3; ++J)
        eq20(I, J) = I == J ? 3 * kn + 2 * ks : kn - ks;
      eq20(I + 3, I + 3) = kn + 1.5 * ks;
    }
    eq20 *= alpha / 15;
    const Eigen::Matrix<double, 6, 1> e(1e-3, -0.4e-3, 0.7e-3, 0.5e-3, -0.2e-3, 0.9e-3);
    const double affine = 0.5 * e.dot(eq20 * e);
    EXPECT_NEAR(density(e.data()), affine, 1e-12 * std::abs(affine)) << "r " << r;
    // Polarisation: C_IJ = W(e_I + e_J) - W(e_I) - W(e_J), C_II = 2 W(e_I), unit strains 1e-3.
    double unit[6][6] = {};
    for (int I = 0; I < 6; ++I)
      unit[I][I] = 1e-3;
    for (int I = 0; I < 6; ++I)
      for (int J = 0; J < 6; ++J) {
        double both[6];
        for (int c = 0; c < 6; ++c)
          both[c] = unit[I][c] + unit[J][c];
        read(I, J) = I == J ? 2 * density(unit[I]) / 1e-6
                            : (density(both) - density(unit[I]) - density(unit[J])) / 1e-6;
      }
    EXPECT_LT((read - eq20).cwiseAbs().maxCoeff(), 1e-9 * eq20.cwiseAbs().maxCoeff()) << "r " << r;
    const Eigen::Matrix<double, 6, 6> S = read.inverse();
    EXPECT_NEAR(-S(0, 1) / S(0, 0), (1 - r) / (4 + r), 1e-9) << "r " << r; // Eq. 23
    EXPECT_NEAR(-S(2, 0) / S(2, 2), (1 - r) / (4 + r), 1e-9) << "r " << r;
    const double E = 1 / S(0, 0), nu = (1 - r) / (4 + r);
    EXPECT_NEAR(kn, 3 * E / (alpha * (1 - 2 * nu)), 1e-9 * kn) << "r " << r; // Eq. 21
  }
}

TEST(Dlsm, RefusesWhatItCannotTake) {
  const BondLawStyle& s = bond_law_style("dlsm");
  EXPECT_TRUE(s.layout.same_as(DofLayout::point3d()));
  BondLawParams p;
  p.ks = -0.3 * p.kn;
  EXPECT_NO_THROW(s.check(p));
  EXPECT_EQ(s.stiff_components(p), 0b111);
  EXPECT_EQ(s.floating_components(p), 0);
  p.dwr = 0.5;
  p.tensile_strength = 1e6;
  try {
    s.check(p);
    ADD_FAILURE() << "dlsm took dwr and a strength";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bonds.dwr"), std::string::npos) << what;
    EXPECT_NE(what.find("bonds.tensile_strength"), std::string::npos) << what;
  }
  // The registry's bonds are the law's; a 2D model and a flat block (neighbours in a plane, no
  // 3D least squares) are refused, the latter naming a particle.
  const Block b(2, 2, 2, 0.2);
  EXPECT_EQ(s.bonds(b.m)->style(), "dlsm");
  EXPECT_EQ(s.bonds(b.m)->size(), b.m.bonds.size());
  Model flat = b.m;
  flat.layout = DofLayout::point2d();
  EXPECT_THROW(DlsmBonds{flat}, std::invalid_argument);
  try {
    DlsmBonds law(test::cubic_dlsm_model(3, 3, 1, 0.2));
    ADD_FAILURE() << "a one-layer block was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("particle 0"), std::string::npos) << e.what();
  }
}

// The clouds are fitted on the threads above 4096 particles; a bad bond is still reported for the
// lowest particle it touches, as one pass in id order would: two bonds given twice, the first
// from particle 3000, the other from 2500.
TEST(Dlsm, ABondGivenTwiceIsNamedByItsLowestParticleOnAnyThreadCount) {
  Model m = test::cubic_dlsm_model(17, 17, 17, 0.2); // 4913 particles
  for (std::int32_t from : {3000, 2500}) {
    std::size_t k = 0;
    while (m.bonds.i[k] != from)
      ++k;
    m.bonds.i.push_back(m.bonds.i[k]), m.bonds.j.push_back(m.bonds.j[k]);
    m.bonds.nx.push_back(m.bonds.nx[k]), m.bonds.ny.push_back(m.bonds.ny[k]);
    m.bonds.nz.push_back(m.bonds.nz[k]), m.bonds.length.push_back(m.bonds.length[k]);
    m.bonds.gap.push_back(m.bonds.gap[k]);
  }
  const std::int32_t j = m.bonds.j.back();
  try {
    DlsmBonds law(m);
    ADD_FAILURE() << "a bond given twice was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("particle 2500 is bonded twice to particle " +
                                         std::to_string(j)),
              std::string::npos)
        << e.what();
  }
}

// A case file can name the law (its choices are the registry's) but has no 3D packing yet: the
// run is refused before anything is built, naming the law.
TEST(Dlsm, ACaseFileIsRefusedUntilItHasA3DPacking) {
  try {
    run_static_case(parse_case("[bonds]\nlaw = \"dlsm\"\n", "dlsm.toml"), "");
    ADD_FAILURE() << "a 2D case ran the DLSM";
  } catch (const CaseError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bonds.law = \"dlsm\""), std::string::npos) << what;
    EXPECT_NE(what.find("3D"), std::string::npos) << what;
  }
}
