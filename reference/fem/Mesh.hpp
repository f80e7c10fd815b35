#pragma once
// Structured meshes of a rectangle for the finite element reference: nx x ny equal elements of
// one type, nodes numbered row by row from the bottom left so that node p owns DOFs 2p (ux) and
// 2p + 1 (uy).
#include <array>
#include <functional>
#include <vector>

#include "reference/fem/Element.hpp"

namespace bdem::fem {

/// A vector field of the plane: displacements, body forces.
using VectorField = std::function<std::array<double, 2>(double x, double y)>;

struct Mesh {
  ElementType type = ElementType::Q4;
  double x0 = 0, y0 = 0, width = 0, height = 0;
  long nx = 0, ny = 0;            ///< elements along x and along y; element e = ex + nx * ey
  std::vector<double> xy;         ///< x y per node
  std::vector<long> connectivity; ///< nodes_per_element(type) per element, in Element.hpp's order

  long nodes() const { return static_cast<long>(xy.size() / 2); }
  long elements() const { return nx * ny; }
  long dofs() const { return 2 * nodes(); }
  int element_nodes() const { return nodes_per_element(type); }
  const long* element(long e) const { return connectivity.data() + e * element_nodes(); }
  double x(long node) const { return xy[2 * node]; }
  double y(long node) const { return xy[2 * node + 1]; }
  double dx() const { return width / static_cast<double>(nx); }
  double dy() const { return height / static_cast<double>(ny); }
};

/// The mesh of [x0, x0 + width] x [y0, y0 + height] with round(width / h) (at least 1) elements
/// along x and round(height / h) along y. Throws std::invalid_argument for a non-positive or
/// non-finite size or h.
Mesh make_rectangle_mesh(double x0, double y0, double width, double height, double h,
                         ElementType type);

/// Where a point lies: its element and reference coordinates there.
struct ElementPoint {
  long element = -1;
  double xi = 0, eta = 0;
};
/// Points on an element boundary go to the element above/right of it (the field is continuous, so
/// either is right). A point outside the rectangle by more than 1e-9 of an element throws
/// std::out_of_range.
ElementPoint locate(const Mesh& mesh, double x, double y);

/// The shape functions of element e mapped to (xi, eta): the point, the Jacobian determinant
/// of the map and the x, y derivatives. The map is isoparametric, so nothing here assumes the
/// element is a rectangle.
struct MappedShape {
  ShapeValues reference;
  double x = 0, y = 0, det_jacobian = 0;
  std::array<double, max_element_nodes> dN_dx{}, dN_dy{};
};
MappedShape map_shape_functions(const Mesh& mesh, long element, double xi, double eta);

enum class Side { Bottom, Right, Top, Left };

/// Every node on a side, in increasing x (bottom, top) or y (left, right).
std::vector<long> nodes_on_side(const Mesh& mesh, Side side);
/// The nodes of a side whose coordinate along it (x on bottom and top, y on left and right) lies
/// in [a, b], inclusive up to 1e-9 of an element so that a node at an end is never lost to
/// round-off.
std::vector<long> nodes_in_segment(const Mesh& mesh, Side side, double a, double b);
/// The node closest to (x, y), the lower number on a tie.
long nearest_node(const Mesh& mesh, double x, double y);

} // namespace bdem::fem
