// The 2D linear-elastic finite element reference (reference/fem): elements, meshes, the patch
// test, convergence on a manufactured solution, the uniaxial test's closed forms, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "reference/fem/Elasticity.hpp"
#include "reference/fem/FemProblem.hpp"
#include "reference/fem/Field.hpp"
#include "reference/fem/Mesh.hpp"
#include "tests/param_name.hpp"

using namespace bdem::fem;

namespace {
constexpr ElementType all_types[] = {ElementType::Q4, ElementType::Q8, ElementType::Q9};
constexpr PlaneCondition all_planes[] = {PlaneCondition::Stress, PlaneCondition::Strain};

std::string label(ElementType t, PlaneCondition p) {
  return to_string(t) + ", " + to_string(p);
}

std::string element_name(const testing::TestParamInfo<ElementType>& i) {
  return bdem::test::param_name(to_string(i.param));
}
std::string
element_and_plane_name(const testing::TestParamInfo<std::tuple<ElementType, PlaneCondition>>& i) {
  return bdem::test::param_name(label(std::get<0>(i.param), std::get<1>(i.param)));
}

template <class F>
void expect_invalid(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}
} // namespace

// Parameters: each element type; each with each plane condition.
class EachElement : public testing::TestWithParam<ElementType> {};
class EachElementAndPlane : public testing::TestWithParam<std::tuple<ElementType, PlaneCondition>> {
};

INSTANTIATE_TEST_SUITE_P(Fem, EachElement, testing::ValuesIn(all_types), element_name);
INSTANTIATE_TEST_SUITE_P(Fem, EachElementAndPlane,
                         testing::Combine(testing::ValuesIn(all_types),
                                          testing::ValuesIn(all_planes)),
                         element_and_plane_name);

TEST_P(EachElement, ShapeFunctionsInterpolateAndSumToOne) {
  const ElementType t = GetParam();
  const int n = nodes_per_element(t);
  for (int b = 0; b < n; ++b) {
    const auto r = node_reference_coordinates(t, b);
    const ShapeValues s = shape_functions(t, r[0], r[1]);
    for (int a = 0; a < n; ++a)
      EXPECT_NEAR(s.N[a], a == b ? 1 : 0, 1e-15) << to_string(t) << " " << a << " at " << b;
  }
  const ShapeValues s = shape_functions(t, 0.31, -0.72);
  double sum = 0, dx = 0, dy = 0;
  for (int a = 0; a < n; ++a)
    sum += s.N[a], dx += s.dN_dxi[a], dy += s.dN_deta[a];
  EXPECT_NEAR(sum, 1, 1e-15);
  EXPECT_NEAR(dx, 0, 1e-15);
  EXPECT_NEAR(dy, 0, 1e-15);
  // Derivatives against central differences.
  const double d = 1e-6;
  const ShapeValues px = shape_functions(t, 0.31 + d, -0.72),
                    mx = shape_functions(t, 0.31 - d, -0.72);
  const ShapeValues py = shape_functions(t, 0.31, -0.72 + d),
                    my = shape_functions(t, 0.31, -0.72 - d);
  for (int a = 0; a < n; ++a) {
    EXPECT_NEAR(s.dN_dxi[a], (px.N[a] - mx.N[a]) / (2 * d), 1e-9);
    EXPECT_NEAR(s.dN_deta[a], (py.N[a] - my.N[a]) / (2 * d), 1e-9);
  }
}

TEST(FemElement, GaussRulesAreExactToDegreeTwoNMinusOne) {
  for (int n = 1; n <= 10; ++n) {
    const GaussRule g = gauss_legendre(n);
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double q = 0;
      for (int i = 0; i < n; ++i)
        q += g.weights[i] * std::pow(g.points[i], k);
      EXPECT_NEAR(q, k % 2 ? 0.0 : 2.0 / (k + 1), 1e-14) << n << " points, x^" << k;
    }
  }
}

TEST(FemElasticity, ConstitutiveMatricesHaveTheClosedFormModuli) {
  // The uniaxial test below checks the normal terms; the shear term is checked here, as the
  // shear modulus E / (2 (1 + nu)) that both conditions share.
  const double E = 3e9, nu = 0.3;
  const Eigen::Matrix3d S = constitutive_matrix({E, nu, PlaneCondition::Stress});
  const Eigen::Matrix3d P = constitutive_matrix({E, nu, PlaneCondition::Strain});
  const double G = E / (2 * (1 + nu)), lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  EXPECT_NEAR(S(2, 2) / G, 1, 1e-15);
  EXPECT_NEAR(P(2, 2) / G, 1, 1e-15);
  EXPECT_NEAR(S(0, 0) / (E / (1 - nu * nu)), 1, 1e-15);
  EXPECT_NEAR(S(0, 1) / (nu * E / (1 - nu * nu)), 1, 1e-15);
  EXPECT_NEAR(P(0, 0) / (lambda + 2 * G), 1, 1e-15);
  EXPECT_NEAR(P(0, 1) / lambda, 1, 1e-15);
  for (const Eigen::Matrix3d& D : {S, P}) {
    EXPECT_EQ(D(0, 2), 0);
    EXPECT_EQ(D(1, 2), 0);
    EXPECT_EQ(D(0, 0), D(1, 1));
    EXPECT_EQ(D(0, 1), D(1, 0));
  }
}

TEST_P(EachElement, MeshCountsSidesAndSegments) {
  // round(3 / 0.4) = 8 (7.5 rounds up), round(1.1 / 0.4) = 3.
  const ElementType t = GetParam();
  const Mesh m = make_rectangle_mesh(-1, 2, 3, 1.1, 0.4, t);
  EXPECT_EQ(m.nx, 8);
  EXPECT_EQ(m.ny, 3);
  const long fine = (2 * 8 + 1) * (2 * 3 + 1);
  const long expected = t == ElementType::Q4 ? 9 * 4 : t == ElementType::Q9 ? fine : fine - 8 * 3;
  EXPECT_EQ(m.nodes(), expected) << to_string(t);
  const auto top = nodes_on_side(m, Side::Top);
  EXPECT_EQ(static_cast<long>(top.size()), (t == ElementType::Q4 ? 1 : 2) * 8 + 1);
  EXPECT_TRUE(
      std::is_sorted(top.begin(), top.end(), [&](long a, long b) { return m.x(a) < m.x(b); }));
  EXPECT_EQ(m.x(top.back()), 2.0);
  EXPECT_EQ(m.y(top.back()), 3.1);
  // Ends of a segment that fall on nodes are included.
  const auto seg = nodes_in_segment(m, Side::Top, -1 + 3 * 2.0 / 8, -1 + 3 * 5.0 / 8);
  EXPECT_EQ(static_cast<long>(seg.size()), (t == ElementType::Q4 ? 1 : 2) * 3 + 1);
  EXPECT_EQ(nodes_on_side(m, Side::Left).size(), nodes_on_side(m, Side::Right).size());
}

TEST(FemMesh, HasAtLeastOneElement) {
  EXPECT_EQ(make_rectangle_mesh(0, 0, 1, 1, 5, ElementType::Q4).nx, 1);
}

TEST_P(EachElement, AssemblyRigidMotionsCostNoForceAndThePatternIsLowerSorted) {
  const ElementType t = GetParam();
  const Mesh m = make_rectangle_mesh(0.5, -0.3, 2, 1.5, 0.5, t);
  const auto K = assemble_stiffness(m, {3e9, 0.25, PlaneCondition::Strain});
  for (long c = 0; c < K.n; ++c) {
    EXPECT_EQ(K.rowind[K.colptr[c]], c); // diagonal first
    for (long k = K.colptr[c] + 1; k < K.colptr[c + 1]; ++k)
      ASSERT_LT(K.rowind[k - 1], K.rowind[k]);
  }
  for (int mode = 0; mode < 3; ++mode) {
    std::vector<double> u(m.dofs());
    for (long p = 0; p < m.nodes(); ++p) {
      u[2 * p] = mode == 0 ? 1 : mode == 1 ? 0 : -m.y(p);
      u[2 * p + 1] = mode == 0 ? 0 : mode == 1 ? 1 : m.x(p);
    }
    const auto f = K.multiply(u);
    const double kmax = *std::max_element(K.values.begin(), K.values.end());
    for (double v : f)
      EXPECT_NEAR(v, 0, 1e-12 * kmax) << to_string(t) << " mode " << mode;
  }
}

TEST_P(EachElementAndPlane, PatchLinearFieldIsReproducedToRoundOff) {
  // u = a + G x on the boundary: every node inside and every point between must follow it.
  auto linear = [](double x, double y) -> std::array<double, 2> {
    return {1e-3 + 2e-4 * x - 3e-4 * y, -5e-4 + 1e-4 * x + 4e-4 * y};
  };
  const auto [t, p] = GetParam();
  const Mesh m = make_rectangle_mesh(-1.2, 0.7, 3, 2.2, 0.5, t); // 6 x 4, 0.5 x 0.55
  Constraints bc;
  for (Side s : {Side::Bottom, Side::Right, Side::Top, Side::Left})
    for (long n : nodes_on_side(m, s)) {
      const auto v = linear(m.x(n), m.y(n));
      bc.fix(n, 0, v[0]);
      bc.fix(n, 1, v[1]);
    }
  const Solution sol = solve(m, {2e9, 0.3, p}, bc);
  EXPECT_GT(sol.unknowns, 0);
  EXPECT_LT(sol.residual, 1e-13);
  const double scale = 2e-3;
  double worst = 0;
  for (long n = 0; n < m.nodes(); ++n) {
    const auto v = linear(m.x(n), m.y(n));
    worst = std::max({worst, std::abs(sol.u[2 * n] - v[0]), std::abs(sol.u[2 * n + 1] - v[1])});
  }
  EXPECT_LT(worst / scale, 1e-12) << label(t, p);
  for (double x : {-1.2, -0.37, 0.5, 1.8})
    for (double y : {0.7, 1.234, 2.9}) {
      const auto uh = displacement_at(m, sol.u, x, y), v = linear(x, y);
      EXPECT_NEAR(uh[0], v[0], 1e-12 * scale) << label(t, p);
      EXPECT_NEAR(uh[1], v[1], 1e-12 * scale) << label(t, p);
    }
}

namespace {
// u = (sin(pX) sin(qY), cos(pX) cos(qY)) on [x0, x0 + W] x [y0, y0 + H], X = x - x0, Y = y - y0:
// not zero on the boundary, so the Dirichlet values are exercised as well; b = -div(D eps(u)).
struct Manufactured {
  double x0 = 1, y0 = -0.5, W = 2, H = 1, amplitude = 1e-3;
  double p = std::numbers::pi / W, q = std::numbers::pi / H;
  std::array<double, 2> u(double x, double y) const {
    const double X = p * (x - x0), Y = q * (y - y0);
    return {amplitude * std::sin(X) * std::sin(Y), amplitude * std::cos(X) * std::cos(Y)};
  }
  std::array<double, 2> body_force(const Eigen::Matrix3d& D, double x, double y) const {
    const double X = p * (x - x0), Y = q * (y - y0);
    const double ux = std::sin(X) * std::sin(Y), uy = std::cos(X) * std::cos(Y);
    const double ux_xx = -p * p * ux, ux_yy = -q * q * ux,
                 ux_xy = p * q * std::cos(X) * std::cos(Y);
    const double uy_xx = -p * p * uy, uy_yy = -q * q * uy,
                 uy_xy = p * q * std::sin(X) * std::sin(Y);
    const double d11 = D(0, 0), d12 = D(0, 1), d33 = D(2, 2);
    return {-amplitude * (d11 * ux_xx + d12 * uy_xy + d33 * (ux_yy + uy_xy)),
            -amplitude * (d33 * (ux_xy + uy_xx) + d12 * ux_xy + d11 * uy_yy)};
  }
};
} // namespace

TEST_P(EachElementAndPlane, ManufacturedL2ErrorConvergesAtTheElementOrder) {
  const Manufactured ms;
  const auto [t, p] = GetParam();
  const Material mat{2.5e9, 0.3, p};
  const Eigen::Matrix3d D = constitutive_matrix(mat);
  const VectorField exact = [&](double x, double y) { return ms.u(x, y); };
  const VectorField b = [&](double x, double y) { return ms.body_force(D, x, y); };
  std::vector<double> errors;
  for (double h : {0.5, 0.25, 0.125, 0.0625}) { // 4 x 2 to 32 x 16 elements
    const Mesh m = make_rectangle_mesh(ms.x0, ms.y0, ms.W, ms.H, h, t);
    Constraints bc;
    for (Side s : {Side::Bottom, Side::Right, Side::Top, Side::Left})
      for (long n : nodes_on_side(m, s)) {
        const auto v = ms.u(m.x(n), m.y(n));
        bc.fix(n, 0, v[0]);
        bc.fix(n, 1, v[1]);
      }
    const Solution sol = solve(m, mat, bc, body_force_load(m, b));
    EXPECT_LT(sol.residual, 1e-10);
    const double norm = displacement_l2_error(m, std::vector<double>(m.dofs(), 0.0), exact);
    errors.push_back(displacement_l2_error(m, sol.u, exact) / norm);
  }
  const double expected = t == ElementType::Q4 ? 2 : 3;
  std::string report;
  for (std::size_t k = 0; k + 1 < errors.size(); ++k) {
    const double rate = std::log2(errors[k] / errors[k + 1]);
    char text[32];
    std::snprintf(text, sizeof text, " %.3f", rate);
    report += text;
    EXPECT_NEAR(rate, expected, 0.2) << label(t, p) << " refinement " << k;
  }
  std::printf("[ rates    ] %s: relative L2 error %.3e -> %.3e, rates%s\n", label(t, p).c_str(),
              errors.front(), errors.back(), report.c_str());
}

TEST_P(EachElementAndPlane, UniaxialReactionAndLateralFieldMatchTheClosedForms) {
  const double x0 = 0.3, y0 = 0.1, W = 2, H = 3, U = 1e-3, E = 7e9, nu = 0.27;
  const auto [t, p] = GetParam();
  const Mesh m = make_rectangle_mesh(x0, y0, W, H, 0.25, t);
  Constraints bc;
  bc.rollers(m, Side::Bottom);
  const long pin = nearest_node(m, x0 + W / 2, y0); // the x-translation's pin
  bc.fix(pin, 0, 0.0);
  bc.punch(m, Side::Top, x0, x0 + W, -U); // the whole top
  const Solution sol = solve(m, {E, nu, p}, bc);
  const bool stress = p == PlaneCondition::Stress;
  const double modulus = stress ? E : E / (1 - nu * nu);
  const double lateral = stress ? nu : nu / (1 - nu);
  const double force = modulus * W * U / H;
  const auto top = nodes_on_side(m, Side::Top), bottom = nodes_on_side(m, Side::Bottom);
  EXPECT_NEAR(total_reaction(sol, top, 1) / -force, 1, 1e-10) << label(t, p);
  EXPECT_NEAR(total_reaction(sol, bottom, 1) / force, 1, 1e-10) << label(t, p);
  EXPECT_NEAR(sol.reaction[2 * pin] / force, 0, 1e-10) << label(t, p);
  double worst_x = 0, worst_y = 0;
  for (long n = 0; n < m.nodes(); ++n) {
    worst_x = std::max(worst_x, std::abs(sol.u[2 * n] - lateral * U / H * (m.x(n) - m.x(pin))));
    worst_y = std::max(worst_y, std::abs(sol.u[2 * n + 1] + U * (m.y(n) - y0) / H));
  }
  EXPECT_LT(worst_x / (lateral * U * W / H), 1e-10) << label(t, p);
  EXPECT_LT(worst_y / U, 1e-10) << label(t, p);
}

TEST(FemUniaxial, APartialPunchPressesOnlyItsNodes) {
  const Mesh m = make_rectangle_mesh(0, 0, 4, 2, 0.25, ElementType::Q8);
  Constraints bc;
  bc.rollers(m, Side::Bottom);
  bc.rollers(m, Side::Left);
  const double a = 1, b = 2;
  bc.punch(m, Side::Top, a, b, -1e-3);
  const Solution sol = solve(m, {1e9, 0.2, PlaneCondition::Stress}, bc);
  const auto under = nodes_in_segment(m, Side::Top, a, b);
  EXPECT_EQ(under.size(), 9u); // x = 1, 1.125, ..., 2: both ends included
  const double F = total_reaction(sol, under, 1);
  EXPECT_LT(F, 0); // the punch pushes down on the body
  EXPECT_NEAR(total_reaction(sol, nodes_on_side(m, Side::Bottom), 1) / -F, 1, 1e-10);
  for (long n : nodes_on_side(m, Side::Top))
    if (m.x(n) > b + 0.1) {
      EXPECT_EQ(sol.reaction[2 * n + 1], 0.0); // free there
    }
  const auto mid = displacement_at(m, sol.u, 1.5, 2);
  EXPECT_NEAR(mid[1], -1e-3, 1e-15);
}

TEST(FemBadInput, ThrowsWithAClearMessage) {
  const Mesh m = make_rectangle_mesh(0, 0, 1, 1, 0.5, ElementType::Q4);
  const PlaneCondition stress = PlaneCondition::Stress, strain = PlaneCondition::Strain;
  expect_invalid([] { validate({0, 0.3, PlaneCondition::Stress}); }, "E must be positive");
  expect_invalid([] { validate({-1, 0.3, PlaneCondition::Strain}); }, "E must be positive");
  expect_invalid([] { validate({NAN, 0.3, PlaneCondition::Strain}); }, "E must be positive");
  expect_invalid(
      [] {
        validate({1e9, 0.5, PlaneCondition::Strain});
      },
      "outside (-1, 0.5) for plane strain");
  expect_invalid([] { validate({1e9, -1, PlaneCondition::Strain}); }, "outside (-1, 0.5)");
  expect_invalid(
      [] {
        validate({1e9, 1, PlaneCondition::Stress});
      },
      "outside (-1, 1) for plane stress");
  expect_invalid([] { validate({1e9, -1.2, PlaneCondition::Stress}); }, "outside (-1, 1)");
  EXPECT_NO_THROW(validate({1e9, 0.7, stress})); // a 2D continuum, as a DEM's apparent ratio
  expect_invalid([&] { validate({1e9, 0.7, strain}); }, "Poisson's ratio nu = 0.7");
  expect_invalid([&] { assemble_stiffness(m, {1e9, 0.5, strain}); }, "Poisson");
  expect_invalid([] { make_rectangle_mesh(0, 0, 1, 1, 0, ElementType::Q4); }, "element size h");
  expect_invalid([] { make_rectangle_mesh(0, 0, 1, 1, -0.1, ElementType::Q8); }, "element size h");
  expect_invalid([] { make_rectangle_mesh(0, 0, 1, 1, NAN, ElementType::Q9); }, "element size h");
  expect_invalid([] { make_rectangle_mesh(0, 0, 1, 1, 1e-9, ElementType::Q4); }, "more than 1e5");
  expect_invalid([] { make_rectangle_mesh(0, 0, 0, 1, 0.1, ElementType::Q4); }, "the width");
  expect_invalid([] { make_rectangle_mesh(0, 0, 1, -2, 0.1, ElementType::Q4); }, "the height");
  Constraints bc;
  bc.fix(0, 1, 0.0);
  bc.fix(0, 1, 0.0); // the same value again is fine
  expect_invalid([&] { bc.fix(0, 1, 1e-3); }, "conflict");
  expect_invalid([&] { bc.fix(0, 2, 0.0); }, "component 2");
  expect_invalid([&] { bc.punch(m, Side::Top, 0.1, 0.2, -1e-3); }, "no node");
  Constraints far;
  far.fix(1000, 0, 0.0);
  expect_invalid([&] { solve(m, {1e9, 0.3, stress}, far); }, "the mesh has 9 nodes");
  expect_invalid([&] { solve(m, {1e9, 0.3, stress}, bc, std::vector<double>(3)); }, "18 DOFs");
  EXPECT_THROW(displacement_at(m, std::vector<double>(m.dofs()), 1.5, 0.5), std::out_of_range);
}

TEST(FemBadInput, AFreeRigidModeIsReportedNotSolved) {
  const Mesh m = make_rectangle_mesh(0, 0, 2, 2, 0.5, ElementType::Q9);
  Constraints bc; // rollers and a punch, but nothing holds the x-translation
  bc.rollers(m, Side::Bottom);
  bc.punch(m, Side::Top, 0, 2, -1e-3);
  try {
    solve(m, {1e9, 0.3, PlaneCondition::Stress}, bc);
    ADD_FAILURE() << "a singular system was solved";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rigid-body mode"), std::string::npos) << e.what();
  }
}
