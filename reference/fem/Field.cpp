#include "reference/fem/Field.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace bdem::fem {
namespace {
void check_size(const Mesh& mesh, const std::vector<double>& u) {
  if (static_cast<long>(u.size()) != mesh.dofs())
    throw std::invalid_argument("FEM field has " + std::to_string(u.size()) +
                                " values, the mesh has " + std::to_string(mesh.dofs()) + " DOFs");
}
} // namespace

std::array<double, 2> displacement_at(const Mesh& mesh, const std::vector<double>& u, double x,
                                      double y) {
  check_size(mesh, u);
  const ElementPoint p = locate(mesh, x, y);
  const ShapeValues s = shape_functions(mesh.type, p.xi, p.eta);
  const long* nodes = mesh.element(p.element);
  std::array<double, 2> v{0, 0};
  for (int a = 0; a < mesh.element_nodes(); ++a) {
    v[0] += s.N[a] * u[2 * nodes[a]];
    v[1] += s.N[a] * u[2 * nodes[a] + 1];
  }
  return v;
}

double displacement_l2_error(const Mesh& mesh, const std::vector<double>& u,
                             const VectorField& exact, int gauss_points) {
  check_size(mesh, u);
  const GaussRule g =
      gauss_legendre(gauss_points > 0 ? gauss_points : default_gauss_points(mesh.type) + 2);
  double sum = 0;
  for (long e = 0; e < mesh.elements(); ++e) {
    const long* nodes = mesh.element(e);
    for (std::size_t i = 0; i < g.points.size(); ++i)
      for (std::size_t j = 0; j < g.points.size(); ++j) {
        const MappedShape s = map_shape_functions(mesh, e, g.points[i], g.points[j]);
        double ux = 0, uy = 0;
        for (int a = 0; a < mesh.element_nodes(); ++a) {
          ux += s.reference.N[a] * u[2 * nodes[a]];
          uy += s.reference.N[a] * u[2 * nodes[a] + 1];
        }
        const auto ue = exact(s.x, s.y);
        sum += g.weights[i] * g.weights[j] * s.det_jacobian *
               ((ux - ue[0]) * (ux - ue[0]) + (uy - ue[1]) * (uy - ue[1]));
      }
  }
  return std::sqrt(sum);
}

} // namespace bdem::fem
