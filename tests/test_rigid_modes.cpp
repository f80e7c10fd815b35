// The rigid-body modes of model/DofLayout against the assembled stiffness of free (unsupported)
// lattices: K m = 0 for each of them, for each law, and they span the whole null space where the
// lattice is rigid (3 in 2D, with rotations or without).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "assembly/assemble_stiffness.hpp"
#include "interactions/law_registry.hpp"
#include "statics/StaticSolve.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {
Model lattice(int N, const std::string& law, double r, double dwr) {
  Model m = test::triangle_model(N, 0.01, r, dwr);
  m.law.name = law;
  m.layout = bond_law_style(law).layout;
  return m;
}

std::vector<std::vector<double>> modes_in_unknowns(const Model& m, const DofMap& dofs) {
  const auto full = rigid_body_modes(
      m.layout, {m.particles.x.data(), m.particles.y.data(), nullptr}, m.particles.size());
  std::vector<std::vector<double>> x;
  for (const auto& f : full)
    x.push_back(dofs.restrict_to_unknowns(f));
  return x;
}

double max_abs(const std::vector<double>& v) {
  double s = 0;
  for (double a : v)
    s = std::max(s, std::abs(a));
  return s;
}

struct Case {
  const char* law;
  double r, dwr;
  int null_dim; // of the free lattice's K
};
const Case kCases[] = {{"bonded_disk", 0.3, 0.5, 3},
                       {"bonded_disk", 0.0, 0.0, 3}, // rotations eliminated
                       {"bonded_disk", 0.0, 0.5, 4}, // and the uniform rotation floats
                       {"central", 0.0, 0.0, 3}};

std::string case_name(const testing::TestParamInfo<Case>& i) {
  return test::param_name(i.param.law, {{"r", i.param.r}, {"dwr", i.param.dwr}});
}
} // namespace

// Parameter: a law with its ks/kn and dwr, and the free lattice's null-space dimension.
class ForEachLaw : public testing::TestWithParam<Case> {};

INSTANTIATE_TEST_SUITE_P(RigidBodyModes, ForEachLaw, testing::ValuesIn(kCases), case_name);

TEST_P(ForEachLaw, AnnihilateTheFreeT100Stiffness) {
  const Case& c = GetParam();
  const Model m = lattice(100, c.law, c.r, c.dwr);
  const DofMap dofs = model_unknowns(m);
  StiffnessAssembler a(m, dofs);
  a.assemble();
  const auto modes = modes_in_unknowns(m, dofs);
  ASSERT_EQ(modes.size(), 3u) << c.law;
  const double K = max_abs(a.matrix().values);
  for (std::size_t k = 0; k < modes.size(); ++k) {
    ASSERT_EQ(static_cast<long>(modes[k].size()), dofs.size());
    const double Km = max_abs(a.matrix().multiply(modes[k]));
    EXPECT_LT(Km, 1e-11 * K * max_abs(modes[k])) << c.law << " r " << c.r << " mode " << k;
  }
  // A deformation is no mode: the check can fail.
  std::vector<double> stretch(modes[0].size(), 0.0);
  for (std::size_t p = 0; p < m.particles.size(); ++p)
    stretch[dofs.index(p, 0)] = 1e-3 * m.particles.x[p];
  EXPECT_GT(max_abs(a.matrix().multiply(stretch)), 1e-3 * K * 1e-3);
}

TEST_P(ForEachLaw, SpanTheNullSpaceOfAFreeRigidLattice) {
  const Case& c = GetParam();
  const Model m = lattice(6, c.law, c.r, c.dwr);
  const DofMap dofs = model_unknowns(m);
  const bool no_rotations = std::string(c.law) == "central" || (c.r == 0 && c.dwr == 0);
  EXPECT_EQ(dofs.block_size(), no_rotations ? 2 : 3);
  StiffnessAssembler a(m, dofs);
  a.assemble();
  const SymmetricMatrix& K = a.matrix();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(K.n, K.n);
  for (long col = 0; col < K.n; ++col)
    for (long k = K.colptr[col]; k < K.colptr[col + 1]; ++k)
      D(K.rowind[k], col) = D(col, K.rowind[k]) = K.values[k];
  // Diagonal scaling: rotations and translations differ in units.
  const Eigen::VectorXd s = D.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Ds = s.asDiagonal() * D * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Ds);
  int zero = 0;
  for (long k = 0; k < K.n; ++k)
    zero += es.eigenvalues()[k] < 1e-10 * es.eigenvalues().maxCoeff();
  EXPECT_EQ(zero, c.null_dim) << c.law << " r " << c.r << " dwr " << c.dwr;
  // The modes lie in that null space and are independent: rank 3.
  const auto modes = modes_in_unknowns(m, dofs);
  Eigen::MatrixXd M(K.n, 3);
  for (int k = 0; k < 3; ++k)
    M.col(k) = Eigen::Map<const Eigen::VectorXd>(modes[k].data(), K.n);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gram(M.transpose() * M);
  EXPECT_GT(gram.eigenvalues()[0], 1e-6 * gram.eigenvalues()[2]);
}

TEST(RigidBodyModes, APointLatticeRotatesWithoutAnyRotationalDof) {
  const Model m = lattice(4, "central", 0, 0);
  ASSERT_EQ(m.layout.components, 2);
  const auto modes = rigid_body_modes(
      m.layout, {m.particles.x.data(), m.particles.y.data(), nullptr}, m.particles.size());
  ASSERT_EQ(modes.size(), 3u);
  double cx = 0, cy = 0;
  for (std::size_t p = 0; p < m.particles.size(); ++p)
    cx += m.particles.x[p] / m.particles.size(), cy += m.particles.y[p] / m.particles.size();
  for (std::size_t p = 0; p < m.particles.size(); ++p) {
    EXPECT_EQ(modes[0][2 * p], 1.0);
    EXPECT_EQ(modes[0][2 * p + 1], 0.0);
    EXPECT_EQ(modes[1][2 * p], 0.0);
    EXPECT_EQ(modes[1][2 * p + 1], 1.0);
    EXPECT_NEAR(modes[2][2 * p], -(m.particles.y[p] - cy), 1e-12);
    EXPECT_NEAR(modes[2][2 * p + 1], m.particles.x[p] - cx, 1e-12);
  }
}

// 3D points (DofLayout::point3d, the DLSM's): three translations and three rotations about the
// centroid, u = e_a x (x - c), independent (the DLSM's stiffness annihilates them: test_dlsm.cpp).
TEST(RigidBodyModes, ThreeDPointsHaveSixIndependentModes) {
  const Model m = test::cubic_dlsm_model(3, 4, 2, 0.2);
  const std::size_t n = m.particles.size();
  const auto modes = rigid_body_modes(
      m.layout, {m.particles.x.data(), m.particles.y.data(), m.particles.z.data()}, n);
  ASSERT_EQ(modes.size(), 6u);
  double c[3] = {0, 0, 0};
  for (std::size_t p = 0; p < n; ++p) {
    c[0] += m.particles.x[p] / n;
    c[1] += m.particles.y[p] / n;
    c[2] += m.particles.z[p] / n;
  }
  Eigen::MatrixXd M(3 * n, 6);
  for (std::size_t p = 0; p < n; ++p) {
    const double r[3] = {m.particles.x[p] - c[0], m.particles.y[p] - c[1], m.particles.z[p] - c[2]};
    for (int a = 0; a < 3; ++a) {
      const double e[3] = {a == 0 ? 1.0 : 0.0, a == 1 ? 1.0 : 0.0, a == 2 ? 1.0 : 0.0};
      const double w[3] = {e[1] * r[2] - e[2] * r[1], e[2] * r[0] - e[0] * r[2],
                           e[0] * r[1] - e[1] * r[0]}; // e_a x r
      for (int b = 0; b < 3; ++b) {
        EXPECT_EQ(modes[a][3 * p + b], e[b]) << "translation " << a;
        EXPECT_NEAR(modes[3 + a][3 * p + b], w[b], 1e-12) << "rotation " << a;
      }
    }
  }
  for (int k = 0; k < 6; ++k)
    M.col(k) = Eigen::Map<const Eigen::VectorXd>(modes[k].data(), 3 * n);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gram(M.transpose() * M);
  EXPECT_GT(gram.eigenvalues()[0], 1e-6 * gram.eigenvalues()[5]);
}
