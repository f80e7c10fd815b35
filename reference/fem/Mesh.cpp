#include "reference/fem/Mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bdem::fem {
namespace {
void require_positive(double v, const char* what) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("FEM mesh: ") + what +
                                " must be positive and finite (got " + std::to_string(v) + ")");
}

// Nodes sit on a lattice of (order nx + 1) x (order ny + 1) points, order 2 for the quadratic
// elements; Q8 leaves out the element centres (odd i and odd j).
int order(ElementType type) {
  return type == ElementType::Q4 ? 1 : 2;
}
} // namespace

Mesh make_rectangle_mesh(double x0, double y0, double width, double height, double h,
                         ElementType type) {
  if (!std::isfinite(x0) || !std::isfinite(y0))
    throw std::invalid_argument("FEM mesh: the corner (x0, y0) must be finite");
  require_positive(width, "the width");
  require_positive(height, "the height");
  require_positive(h, "the element size h");
  Mesh m;
  m.type = type;
  m.x0 = x0, m.y0 = y0, m.width = width, m.height = height;
  // Checked before rounding: lround of a huge ratio has no defined value.
  if (width / h > 1e5 || height / h > 1e5)
    throw std::invalid_argument("FEM mesh: element size h = " + std::to_string(h) +
                                " gives more than 1e5 elements along a side");
  m.nx = std::max(1L, std::lround(width / h));
  m.ny = std::max(1L, std::lround(height / h));
  const int o = order(type);
  const long cols = o * m.nx + 1, rows = o * m.ny + 1;
  std::vector<long> id(cols * rows, -1);
  for (long j = 0; j < rows; ++j)
    for (long i = 0; i < cols; ++i) {
      if (type == ElementType::Q8 && i % 2 == 1 && j % 2 == 1) continue;
      id[i + cols * j] = m.nodes();
      // Dividing last keeps the far sides exactly at x0 + width and y0 + height.
      m.xy.push_back(x0 + width * static_cast<double>(i) / static_cast<double>(cols - 1));
      m.xy.push_back(y0 + height * static_cast<double>(j) / static_cast<double>(rows - 1));
    }
  const int n = nodes_per_element(type);
  m.connectivity.reserve(m.elements() * n);
  for (long ey = 0; ey < m.ny; ++ey)
    for (long ex = 0; ex < m.nx; ++ex)
      for (int a = 0; a < n; ++a) {
        const auto r = node_reference_coordinates(type, a);
        // Reference coordinate -1, 0, 1 -> lattice offset 0, o/2, o from the element's corner.
        const long i = o * ex + static_cast<long>(std::lround((r[0] + 1) * o / 2));
        const long j = o * ey + static_cast<long>(std::lround((r[1] + 1) * o / 2));
        m.connectivity.push_back(id[i + cols * j]);
      }
  return m;
}

ElementPoint locate(const Mesh& m, double x, double y) {
  const double sx = (x - m.x0) / m.dx(), sy = (y - m.y0) / m.dy();
  const double tol = 1e-9;
  if (!(sx >= -tol && sx <= m.nx + tol && sy >= -tol && sy <= m.ny + tol))
    throw std::out_of_range("point (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") lies outside the FEM mesh");
  const long ex = std::clamp(static_cast<long>(std::floor(sx)), 0L, m.nx - 1);
  const long ey = std::clamp(static_cast<long>(std::floor(sy)), 0L, m.ny - 1);
  // The map of an axis-aligned rectangle is affine: its inverse is exact.
  ElementPoint p;
  p.element = ex + m.nx * ey;
  p.xi = std::clamp(2 * (sx - static_cast<double>(ex)) - 1, -1.0, 1.0);
  p.eta = std::clamp(2 * (sy - static_cast<double>(ey)) - 1, -1.0, 1.0);
  return p;
}

MappedShape map_shape_functions(const Mesh& m, long e, double xi, double eta) {
  MappedShape g;
  g.reference = shape_functions(m.type, xi, eta);
  const auto& s = g.reference;
  const long* nodes = m.element(e);
  const int n = m.element_nodes();
  double j11 = 0, j12 = 0, j21 = 0, j22 = 0; // d(x, y) / d(xi, eta), rows xi and eta
  for (int a = 0; a < n; ++a) {
    const double xa = m.x(nodes[a]), ya = m.y(nodes[a]);
    g.x += s.N[a] * xa, g.y += s.N[a] * ya;
    j11 += s.dN_dxi[a] * xa, j12 += s.dN_dxi[a] * ya;
    j21 += s.dN_deta[a] * xa, j22 += s.dN_deta[a] * ya;
  }
  g.det_jacobian = j11 * j22 - j12 * j21;
  if (!(g.det_jacobian > 0))
    throw std::runtime_error("FEM element " + std::to_string(e) +
                             " is inverted or degenerate (Jacobian determinant " +
                             std::to_string(g.det_jacobian) + ")");
  for (int a = 0; a < n; ++a) {
    g.dN_dx[a] = (j22 * s.dN_dxi[a] - j12 * s.dN_deta[a]) / g.det_jacobian;
    g.dN_dy[a] = (-j21 * s.dN_dxi[a] + j11 * s.dN_deta[a]) / g.det_jacobian;
  }
  return g;
}

std::vector<long> nodes_on_side(const Mesh& m, Side side) {
  const bool vertical = side == Side::Left || side == Side::Right;
  const double level = side == Side::Bottom ? m.y0
                       : side == Side::Top  ? m.y0 + m.height
                       : side == Side::Left ? m.x0
                                            : m.x0 + m.width;
  // Side nodes carry the level exactly (see make_rectangle_mesh); the tolerance is only a guard.
  const double tol = 1e-9 * std::min(m.dx(), m.dy());
  std::vector<long> out;
  for (long p = 0; p < m.nodes(); ++p)
    if (std::abs((vertical ? m.x(p) : m.y(p)) - level) <= tol) out.push_back(p);
  // Row-by-row numbering already orders the bottom and top; the left and right come out by y too.
  return out;
}

std::vector<long> nodes_in_segment(const Mesh& m, Side side, double a, double b) {
  if (!(a <= b))
    throw std::invalid_argument("FEM segment [" + std::to_string(a) + ", " + std::to_string(b) +
                                "] is empty");
  const bool vertical = side == Side::Left || side == Side::Right;
  const double tol = 1e-9 * (vertical ? m.dy() : m.dx());
  std::vector<long> out;
  for (long p : nodes_on_side(m, side)) {
    const double s = vertical ? m.y(p) : m.x(p);
    if (s >= a - tol && s <= b + tol) out.push_back(p);
  }
  return out;
}

long nearest_node(const Mesh& m, double x, double y) {
  long best = -1;
  double d2 = 0;
  for (long p = 0; p < m.nodes(); ++p) {
    const double d = (m.x(p) - x) * (m.x(p) - x) + (m.y(p) - y) * (m.y(p) - y);
    if (best < 0 || d < d2) best = p, d2 = d;
  }
  return best;
}

} // namespace bdem::fem
