#pragma once
// The finite element displacement field between the nodes: point values (for comparing with
// particle displacements at particle centres) and its L2 distance from a known field.
#include <array>
#include <vector>

#include "reference/fem/Mesh.hpp"

namespace bdem::fem {

/// u_h(x, y) from the nodal displacements u (ux uy per node) and the element's shape functions.
/// Throws std::out_of_range for a point outside the mesh (see locate).
std::array<double, 2> displacement_at(const Mesh& mesh, const std::vector<double>& u, double x,
                                      double y);

/// sqrt(integral over the mesh of |u_h - exact|^2) by a Gauss rule of `gauss_points` per
/// direction in every element (0: the element's default rule plus two, which leaves the
/// quadrature error well below the discretisation error for smooth fields).
double displacement_l2_error(const Mesh& mesh, const std::vector<double>& u,
                             const VectorField& exact, int gauss_points = 0);

} // namespace bdem::fem
