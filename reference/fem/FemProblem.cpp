#include "reference/fem/FemProblem.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace bdem::fem {
namespace {
const char* component_name(int c) {
  return c == 0 ? "ux" : "uy";
}

double norm(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x * x;
  return std::sqrt(s);
}

// The rows and columns of the free DOFs, renumbered in order; a monotone renumbering keeps each
// column's rows sorted. A node keeps whichever of its two DOFs are free, so node_ptr may give it
// one unknown or none.
SymmetricMatrix reduce(const SymmetricMatrix& K, const std::vector<long>& free_index) {
  SymmetricMatrix R;
  R.colptr.assign(1, 0);
  for (long c = 0; c < K.n; ++c) {
    if (free_index[c] < 0) continue;
    for (long k = K.colptr[c]; k < K.colptr[c + 1]; ++k)
      if (free_index[K.rowind[k]] >= 0) {
        R.rowind.push_back(free_index[K.rowind[k]]);
        R.values.push_back(K.values[k]);
      }
    R.colptr.push_back(static_cast<long>(R.rowind.size()));
  }
  R.n = static_cast<long>(R.colptr.size()) - 1;
  const long nodes = K.nodes();
  R.node_ptr.assign(nodes + 1, 0);
  for (long p = 0; p < nodes; ++p) {
    long count = 0;
    for (long d = K.node_ptr[p]; d < K.node_ptr[p + 1]; ++d)
      count += free_index[d] >= 0;
    R.node_ptr[p + 1] = R.node_ptr[p] + count;
  }
  R.node_xy = K.node_xy;
  return R;
}

// For a backend's multigrid: each free DOF's component (ux, uy) within its node, and the mesh's
// rigid-body modes in the free DOFs (the translations and the rotation about the nodes'
// centroid).
UnknownLayout layout_of(const SymmetricMatrix& K, const std::vector<long>& free_index, long n) {
  const long nodes = K.nodes();
  double xc = 0, yc = 0;
  for (long p = 0; p < nodes; ++p)
    xc += K.node_xy[2 * p], yc += K.node_xy[2 * p + 1];
  if (nodes > 0) xc /= nodes, yc /= nodes;
  UnknownLayout l;
  l.block_size = 2;
  l.component.resize(n);
  l.near_null_space.assign(3, std::vector<double>(n, 0.0));
  for (long d = 0; d < 2 * nodes; ++d) {
    const long i = free_index[d];
    if (i < 0) continue;
    const int c = static_cast<int>(d % 2);
    const double x = K.node_xy[d - c] - xc, y = K.node_xy[d - c + 1] - yc;
    l.component[i] = static_cast<std::int8_t>(c);
    l.near_null_space[c][i] = 1;
    l.near_null_space[2][i] = c == 0 ? -y : x;
  }
  return l;
}
} // namespace

void Constraints::fix(long node, int component, double value) {
  if (node < 0)
    throw std::invalid_argument("FEM constraint on node " + std::to_string(node) +
                                ": node numbers start at 0");
  if (component != 0 && component != 1)
    throw std::invalid_argument("FEM constraint: component " + std::to_string(component) +
                                " is neither 0 (ux) nor 1 (uy)");
  if (!std::isfinite(value))
    throw std::invalid_argument("FEM constraint: node " + std::to_string(node) + " " +
                                component_name(component) + " has a non-finite value");
  const auto [it, added] = values_.emplace(2 * node + component, value);
  if (!added && it->second != value)
    throw std::invalid_argument("FEM constraints conflict: node " + std::to_string(node) + " " +
                                component_name(component) + " is held at both " +
                                std::to_string(it->second) + " and " + std::to_string(value));
}

void Constraints::rollers(const Mesh& mesh, Side side) {
  const int normal = side == Side::Left || side == Side::Right ? 0 : 1;
  for (long p : nodes_on_side(mesh, side))
    fix(p, normal, 0.0);
}

void Constraints::punch(const Mesh& mesh, Side side, double a, double b, double value) {
  const int normal = side == Side::Left || side == Side::Right ? 0 : 1;
  const auto nodes = nodes_in_segment(mesh, side, a, b);
  if (nodes.empty())
    throw std::invalid_argument("FEM punch: no node of the side lies in [" + std::to_string(a) +
                                ", " + std::to_string(b) + "]");
  for (long p : nodes)
    fix(p, normal, value);
}

std::vector<Constraint> Constraints::list() const {
  std::vector<Constraint> out;
  out.reserve(values_.size());
  for (const auto& [dof, value] : values_)
    out.push_back({dof / 2, static_cast<int>(dof % 2), value});
  return out;
}

Solution solve(const Mesh& mesh, const Material& material, const Constraints& constraints,
               const std::vector<double>& load, const SolverOptions& options) {
  const long n = mesh.dofs();
  if (!load.empty() && static_cast<long>(load.size()) != n)
    throw std::invalid_argument("FEM load has " + std::to_string(load.size()) +
                                " entries, the mesh has " + std::to_string(n) + " DOFs");
  const std::vector<double> f = load.empty() ? std::vector<double>(n, 0.0) : load;
  Solution s;
  s.u.assign(n, 0.0);
  std::vector<long> free_index(n, 0);
  for (const Constraint& c : constraints.list()) {
    if (c.node >= mesh.nodes())
      throw std::invalid_argument("FEM constraint on node " + std::to_string(c.node) +
                                  ", the mesh has " + std::to_string(mesh.nodes()) + " nodes");
    s.u[2 * c.node + c.component] = c.value;
    free_index[2 * c.node + c.component] = -1;
  }
  for (long d = 0; d < n; ++d)
    if (free_index[d] >= 0) free_index[d] = s.unknowns++;

  const SymmetricMatrix K = assemble_stiffness(mesh, material);
  // Known values to the right-hand side: rhs = f - K u_c, restricted to the free DOFs.
  const std::vector<double> Kuc = K.multiply(s.u);
  std::vector<double> rhs(s.unknowns);
  for (long d = 0; d < n; ++d)
    if (free_index[d] >= 0) rhs[free_index[d]] = f[d] - Kuc[d];

  // Factored even for a zero right-hand side, so that a missing pin is always reported.
  if (s.unknowns > 0) {
    const SymmetricMatrix R = reduce(K, free_index);
    auto solver = make_solver(options);
    const std::string singular = "the FEM system is singular: the constraints leave a rigid-body "
                                 "mode free (pin a node component)";
    try {
      solver->set_unknown_layout(layout_of(K, free_index, s.unknowns));
      solver->analyse(R);
      solver->factor(R);
    } catch (const SingularSystem& e) {
      throw std::runtime_error(singular + "; " + e.what());
    }
    if (solver->suspect_singular()) throw std::runtime_error(singular);
    const std::vector<double> x = solver->solve(rhs);
    const std::vector<double> Rx = R.multiply(x);
    double r2 = 0;
    for (long k = 0; k < R.n; ++k)
      r2 += (Rx[k] - rhs[k]) * (Rx[k] - rhs[k]);
    const double scale = norm(rhs);
    s.residual = scale > 0 ? std::sqrt(r2) / scale : std::sqrt(r2);
    for (long d = 0; d < n; ++d)
      if (free_index[d] >= 0) s.u[d] = x[free_index[d]];
    s.stats = solver->stats();
  }
  for (double v : s.u)
    if (!std::isfinite(v)) throw std::runtime_error("the FEM solve produced non-finite values");

  const std::vector<double> Ku = K.multiply(s.u);
  s.reaction.assign(n, 0.0);
  for (long d = 0; d < n; ++d)
    if (free_index[d] < 0) s.reaction[d] = Ku[d] - f[d];
  return s;
}

double total_reaction(const Solution& solution, const std::vector<long>& nodes, int component) {
  if (component != 0 && component != 1)
    throw std::invalid_argument("FEM reaction: component " + std::to_string(component) +
                                " is neither 0 (ux) nor 1 (uy)");
  double sum = 0;
  for (long p : nodes)
    sum += solution.reaction.at(2 * p + component);
  return sum;
}

} // namespace bdem::fem
