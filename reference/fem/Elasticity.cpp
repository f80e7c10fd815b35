#include "reference/fem/Elasticity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bdem::fem {

std::string to_string(PlaneCondition plane) {
  return plane == PlaneCondition::Stress ? "plane stress" : "plane strain";
}

void validate(const Material& m) {
  if (!(m.E > 0) || !std::isfinite(m.E))
    throw std::invalid_argument(
        "FEM material: Young's modulus E must be positive and finite (got " + std::to_string(m.E) +
        ")");
  const double upper = m.plane == PlaneCondition::Strain ? 0.5 : 1.0;
  if (!(m.nu > -1 && m.nu < upper))
    throw std::invalid_argument("FEM material: Poisson's ratio nu = " + std::to_string(m.nu) +
                                " is outside (-1, " + (upper == 0.5 ? "0.5" : "1") + ") for " +
                                to_string(m.plane));
}

Eigen::Matrix3d constitutive_matrix(const Material& m) {
  validate(m);
  const double nu = m.nu;
  Eigen::Matrix3d D;
  if (m.plane == PlaneCondition::Stress) {
    const double c = m.E / (1 - nu * nu);
    D << c, c * nu, 0, c * nu, c, 0, 0, 0, c * (1 - nu) / 2;
  } else {
    const double c = m.E / ((1 + nu) * (1 - 2 * nu));
    D << c * (1 - nu), c * nu, 0, c * nu, c * (1 - nu), 0, 0, 0, c * (1 - 2 * nu) / 2;
  }
  return D;
}

namespace {
Eigen::MatrixXd element_stiffness(const Mesh& mesh, const Eigen::Matrix3d& D, long e,
                                  const GaussRule& g) {
  const int n = mesh.element_nodes();
  Eigen::MatrixXd Ke = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  Eigen::MatrixXd B(3, 2 * n);
  for (std::size_t i = 0; i < g.points.size(); ++i)
    for (std::size_t j = 0; j < g.points.size(); ++j) {
      const MappedShape s = map_shape_functions(mesh, e, g.points[i], g.points[j]);
      for (int a = 0; a < n; ++a) {
        B(0, 2 * a) = s.dN_dx[a], B(0, 2 * a + 1) = 0;
        B(1, 2 * a) = 0, B(1, 2 * a + 1) = s.dN_dy[a];
        B(2, 2 * a) = s.dN_dy[a], B(2, 2 * a + 1) = s.dN_dx[a];
      }
      Ke.noalias() += (g.weights[i] * g.weights[j] * s.det_jacobian) * B.transpose() * D * B;
    }
  return Ke;
}

// Slot of (row, col), row >= col, in the lower-triangle CSC: rows are sorted, so a binary search.
long slot(const SymmetricMatrix& K, long row, long col) {
  const auto first = K.rowind.begin() + K.colptr[col], last = K.rowind.begin() + K.colptr[col + 1];
  const auto it = std::lower_bound(first, last, row);
  if (it == last || *it != row) throw std::logic_error("FEM assembly: entry outside the pattern");
  return it - K.rowind.begin();
}

// Column 2p holds both DOFs of node p and of every node q > p that shares an element with it;
// column 2p + 1 the same less row 2p. The solvers read a node's neighbours off its first column.
SymmetricMatrix stiffness_pattern(const Mesh& mesh) {
  const long nodes = mesh.nodes();
  const int n = mesh.element_nodes();
  std::vector<std::vector<long>> above(nodes);
  for (long e = 0; e < mesh.elements(); ++e) {
    const long* en = mesh.element(e);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        if (en[b] > en[a]) above[en[a]].push_back(en[b]);
  }
  SymmetricMatrix K;
  K.n = 2 * nodes;
  K.colptr.assign(1, 0);
  for (long p = 0; p < nodes; ++p) {
    auto& q = above[p];
    std::sort(q.begin(), q.end());
    q.erase(std::unique(q.begin(), q.end()), q.end());
    for (int c = 0; c < 2; ++c) {
      for (long r = 2 * p + c; r < 2 * p + 2; ++r)
        K.rowind.push_back(r);
      for (long other : q)
        K.rowind.push_back(2 * other), K.rowind.push_back(2 * other + 1);
      K.colptr.push_back(static_cast<long>(K.rowind.size()));
    }
  }
  K.values.assign(K.rowind.size(), 0.0);
  K.node_ptr.resize(nodes + 1);
  for (long p = 0; p <= nodes; ++p)
    K.node_ptr[p] = 2 * p;
  K.node_xy = mesh.xy;
  return K;
}
} // namespace

Eigen::MatrixXd element_stiffness(const Mesh& mesh, const Material& material, long e) {
  return element_stiffness(mesh, constitutive_matrix(material), e,
                           gauss_legendre(default_gauss_points(mesh.type)));
}

SymmetricMatrix assemble_stiffness(const Mesh& mesh, const Material& material) {
  const Eigen::Matrix3d D = constitutive_matrix(material);
  const GaussRule g = gauss_legendre(default_gauss_points(mesh.type));
  SymmetricMatrix K = stiffness_pattern(mesh);
  const int n = mesh.element_nodes();
  for (long e = 0; e < mesh.elements(); ++e) {
    const Eigen::MatrixXd Ke = element_stiffness(mesh, D, e, g);
    const long* en = mesh.element(e);
    for (int a = 0; a < 2 * n; ++a)
      for (int b = 0; b < 2 * n; ++b) {
        const long row = 2 * en[a / 2] + a % 2, col = 2 * en[b / 2] + b % 2;
        if (row >= col) K.values[slot(K, row, col)] += Ke(a, b);
      }
  }
  return K;
}

std::vector<double> body_force_load(const Mesh& mesh, const VectorField& body_force) {
  const GaussRule g = gauss_legendre(default_gauss_points(mesh.type));
  const int n = mesh.element_nodes();
  std::vector<double> f(mesh.dofs(), 0.0);
  for (long e = 0; e < mesh.elements(); ++e) {
    const long* en = mesh.element(e);
    for (std::size_t i = 0; i < g.points.size(); ++i)
      for (std::size_t j = 0; j < g.points.size(); ++j) {
        const MappedShape s = map_shape_functions(mesh, e, g.points[i], g.points[j]);
        const auto b = body_force(s.x, s.y);
        const double w = g.weights[i] * g.weights[j] * s.det_jacobian;
        for (int a = 0; a < n; ++a) {
          f[2 * en[a]] += w * s.reference.N[a] * b[0];
          f[2 * en[a] + 1] += w * s.reference.N[a] * b[1];
        }
      }
  }
  return f;
}

} // namespace bdem::fem
