// The affine (hyper-elastic) tensor of a bond network against the closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "reference/HyperElastic.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {
// Three bonds at 0, 60 and 120 degrees: the triangle lattice's unit cell, exactly isotropic.
Model lattice_cell(double l, double r) {
  Model m;
  for (int k = 0; k < 3; ++k) {
    const double a = k * std::numbers::pi / 3;
    m.bonds.i.push_back(0);
    m.bonds.j.push_back(1);
    m.bonds.nx.push_back(std::cos(a));
    m.bonds.ny.push_back(std::sin(a));
    m.bonds.length.push_back(l);
    m.bonds.gap.push_back(0);
  }
  m.law = test::lattice_law(r, 0);
  return m;
}
} // namespace

// Parameter: ks/kn.
class TriangleLatticeCell : public testing::TestWithParam<double> {};

TEST_P(TriangleLatticeCell, IsIsotropicAndMatchesTheClosedForm) {
  const double l = 20, cell = l * l * std::sqrt(3.0) / 2; // one particle per cell, three bonds
  const double r = GetParam();
  const AffineElasticity a = affine_elasticity(lattice_cell(l, r), cell);
  EXPECT_LT(a.anisotropy, 1e-14) << r;
  EXPECT_NEAR(a.C(0, 2), 0, 1e-6 * a.C(0, 0));
  EXPECT_NEAR(a.alpha, 3 * l * l / cell, 1e-12);
  EXPECT_NEAR(a.nu, affine_nu_2d(r), 1e-14) << r;
  EXPECT_NEAR(a.E / affine_E_2d(a.alpha, 1e9, r), 1, 1e-14) << r;
  // Plane stress: C11 = E/(1 - nu^2), C12 = nu C11.
  EXPECT_NEAR(a.C(0, 0), a.E / (1 - a.nu * a.nu), 1e-6 * a.C(0, 0));
  EXPECT_NEAR(a.C(0, 1), a.nu * a.C(0, 0), 1e-6 * a.C(0, 0));
  EXPECT_NEAR(a.nu_plane_strain, a.nu / (1 + a.nu), 1e-15); // Eq. 31
}

INSTANTIATE_TEST_SUITE_P(HyperElastic, TriangleLatticeCell,
                         testing::Values(0.0, 0.2, 0.5, 1.0, 2.0), [](const auto& i) {
                           return test::param_name({{"r", i.param}});
                         });

TEST(HyperElastic, RotatedCellGivesTheSameTensor) {
  // Isotropy means invariance: rotate every bond by 17 degrees.
  Model m = lattice_cell(20, 0.3);
  const AffineElasticity a = affine_elasticity(m, 100);
  const double t = 17 * std::numbers::pi / 180;
  for (std::size_t b = 0; b < m.bonds.size(); ++b) {
    const double x = m.bonds.nx[b], y = m.bonds.ny[b];
    m.bonds.nx[b] = std::cos(t) * x - std::sin(t) * y;
    m.bonds.ny[b] = std::sin(t) * x + std::cos(t) * y;
  }
  const AffineElasticity b = affine_elasticity(m, 100);
  EXPECT_LT((a.C - b.C).norm(), 1e-12 * a.C.norm());
}

TEST(HyperElastic, SingleBondDirectionIsMaximallyAnisotropic) {
  Model m = lattice_cell(20, 0.0);
  m.bonds.nx = {1, 1, 1};
  m.bonds.ny = {0, 0, 0};
  const AffineElasticity a = affine_elasticity(m, 100);
  EXPECT_GT(a.anisotropy, 0.3);
  EXPECT_NEAR(a.C(1, 1), 0, 1e-9);
}

TEST(HyperElastic, FiniteTriangleSpecimenIsNearlyIsotropic) {
  const TrianglePacking t = test::triangle(100);
  const Model m = test::triangle_model(100, 0.01, 0.2, 0.0);
  const AffineElasticity a = affine_elasticity(m, t.width() * t.height());
  EXPECT_LT(a.anisotropy, 0.01);
  EXPECT_NEAR(a.nu, 0.25, 0.002);
}
