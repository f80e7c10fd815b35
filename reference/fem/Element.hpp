#pragma once
// The reference element of the 2D elasticity reference: shape functions on [-1, 1]^2 and Gauss
// rules. Node order in every element: corners counter-clockwise from (-1, -1), then the mid-side
// nodes of the bottom, right, top and left sides (Q8, Q9), then the centre (Q9).
#include <array>
#include <string>
#include <vector>

namespace bdem::fem {

enum class ElementType { Q4, Q8, Q9 };

constexpr int max_element_nodes = 9;

int nodes_per_element(ElementType type);
std::string to_string(ElementType type);
/// The Gauss rule that integrates the element stiffness of an undistorted element exactly:
/// 2 points per direction for Q4, 3 for Q8 and Q9.
int default_gauss_points(ElementType type);

/// Reference coordinates (xi, eta) of local node a.
std::array<double, 2> node_reference_coordinates(ElementType type, int a);

/// Shape functions and their derivatives at (xi, eta), one entry per local node.
struct ShapeValues {
  std::array<double, max_element_nodes> N{}, dN_dxi{}, dN_deta{};
};
ShapeValues shape_functions(ElementType type, double xi, double eta);

/// Gauss-Legendre rule on [-1, 1] with n points (1 <= n <= 10): exact for degree 2n - 1.
struct GaussRule {
  std::vector<double> points, weights;
};
GaussRule gauss_legendre(int n);

} // namespace bdem::fem
