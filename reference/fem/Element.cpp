#include "reference/fem/Element.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bdem::fem {
namespace {
constexpr std::array<std::array<double, 2>, 9> reference_nodes = {
    {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {0, -1}, {1, 0}, {0, 1}, {-1, 0}, {0, 0}}};

// 1D quadratic Lagrange polynomials through -1, 0, 1 (index s + 1) and their derivatives; Q9 is
// their tensor product.
double lagrange2(int s, double t) {
  return s == 0 ? 1 - t * t : 0.5 * t * (t + s);
}
double lagrange2_derivative(int s, double t) {
  return s == 0 ? -2 * t : t + 0.5 * s;
}
} // namespace

int nodes_per_element(ElementType type) {
  switch (type) {
  case ElementType::Q4:
    return 4;
  case ElementType::Q8:
    return 8;
  case ElementType::Q9:
    return 9;
  }
  throw std::invalid_argument("unknown element type");
}

std::string to_string(ElementType type) {
  switch (type) {
  case ElementType::Q4:
    return "Q4";
  case ElementType::Q8:
    return "Q8";
  case ElementType::Q9:
    return "Q9";
  }
  return "?";
}

int default_gauss_points(ElementType type) {
  return type == ElementType::Q4 ? 2 : 3;
}

std::array<double, 2> node_reference_coordinates(ElementType type, int a) {
  if (a < 0 || a >= nodes_per_element(type))
    throw std::out_of_range("local node " + std::to_string(a) + " of a " + to_string(type));
  return reference_nodes[a];
}

ShapeValues shape_functions(ElementType type, double xi, double eta) {
  ShapeValues s;
  const int n = nodes_per_element(type);
  for (int a = 0; a < n; ++a) {
    const double xa = reference_nodes[a][0], ya = reference_nodes[a][1];
    if (type == ElementType::Q4) {
      s.N[a] = 0.25 * (1 + xa * xi) * (1 + ya * eta);
      s.dN_dxi[a] = 0.25 * xa * (1 + ya * eta);
      s.dN_deta[a] = 0.25 * ya * (1 + xa * xi);
    } else if (type == ElementType::Q9) {
      const int i = static_cast<int>(xa), j = static_cast<int>(ya);
      s.N[a] = lagrange2(i, xi) * lagrange2(j, eta);
      s.dN_dxi[a] = lagrange2_derivative(i, xi) * lagrange2(j, eta);
      s.dN_deta[a] = lagrange2(i, xi) * lagrange2_derivative(j, eta);
    } else if (xa != 0 && ya != 0) { // Q8 corner
      const double fx = 1 + xa * xi, fy = 1 + ya * eta, g = xa * xi + ya * eta - 1;
      s.N[a] = 0.25 * fx * fy * g;
      s.dN_dxi[a] = 0.25 * xa * fy * (g + fx);
      s.dN_deta[a] = 0.25 * ya * fx * (g + fy);
    } else if (xa == 0) { // Q8 mid-side of the bottom or top
      s.N[a] = 0.5 * (1 - xi * xi) * (1 + ya * eta);
      s.dN_dxi[a] = -xi * (1 + ya * eta);
      s.dN_deta[a] = 0.5 * ya * (1 - xi * xi);
    } else { // Q8 mid-side of the left or right
      s.N[a] = 0.5 * (1 + xa * xi) * (1 - eta * eta);
      s.dN_dxi[a] = 0.5 * xa * (1 - eta * eta);
      s.dN_deta[a] = -eta * (1 + xa * xi);
    }
  }
  return s;
}

GaussRule gauss_legendre(int n) {
  if (n < 1 || n > 10)
    throw std::invalid_argument("Gauss rule with " + std::to_string(n) +
                                " points: expected 1 to 10");
  GaussRule g;
  g.points.resize(n);
  g.weights.resize(n);
  // Newton on the Legendre polynomial P_n from the Chebyshev-like first guess converges to
  // round-off in a few steps for every n this small; tabulating would need ten tables.
  for (int i = 0; i < n; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1, p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1); // p1 = P_n, p0 = P_(n-1)
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    g.points[i] = x;
    g.weights[i] = 2 / ((1 - x * x) * dp * dp);
  }
  return g;
}

} // namespace bdem::fem
