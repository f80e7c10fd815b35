#pragma once
// A linear elastic boundary value problem on a Mesh: Dirichlet constraints, the reduced solve and
// the reactions at the constrained DOFs.
#include <map>
#include <vector>

#include "reference/fem/Elasticity.hpp"
#include "reference/fem/Mesh.hpp"
#include "solvers/LinearSolver.hpp"

namespace bdem::fem {

struct Constraint {
  long node = 0;
  int component = 0; ///< 0 = ux, 1 = uy
  double value = 0;  ///< the prescribed displacement
};

/// Prescribed displacements, one value per (node, component). The same DOF may be constrained
/// again with the same value (a corner shared by two sides); a different value throws
/// std::invalid_argument.
class Constraints {
public:
  void fix(long node, int component, double value);
  /// Rollers: the normal component of every node of a side is zero, the tangential one free.
  void rollers(const Mesh& mesh, Side side);
  /// The normal component (uy on bottom and top, ux on left and right; not signed along the
  /// outward normal) of the nodes in [a, b] along the side (nodes_in_segment) is `value`: a
  /// rigid frictionless punch, e.g. punch(mesh, Side::Top, a, b, -U).
  void punch(const Mesh& mesh, Side side, double a, double b, double value);

  std::vector<Constraint> list() const;
  std::size_t size() const { return values_.size(); }

private:
  std::map<long, double> values_; ///< by DOF 2 node + component
};

struct Solution {
  std::vector<double> u; ///< ux uy per node
  /// K u - f: the force each constraint exerts on the body at its DOF (e.g. negative y on a
  /// punch pressing down on the top); zero at the free DOFs.
  std::vector<double> reaction;
  long unknowns = 0; ///< free DOFs solved for
  double residual =
      0; ///< ||K_ff u_f - (f_f - K_fc u_c)|| / ||f_f - K_fc u_c|| of the reduced system
  SolverStats stats;
};

/// Solves K u = f + reactions with the constrained DOFs eliminated (their known values moved to
/// the right-hand side). `load` is the nodal load over every DOF (body_force_load, say), empty
/// for none. Throws std::invalid_argument for a bad constraint or load size, std::runtime_error
/// when the constraints leave a rigid-body mode free.
Solution solve(const Mesh& mesh, const Material& material, const Constraints& constraints,
               const std::vector<double>& load = {},
               const SolverOptions& solver = {"cholmod", "geometric"});

/// The summed reaction of `component` over `nodes`: the total force of a punch or a support.
double total_reaction(const Solution& solution, const std::vector<long>& nodes, int component);

} // namespace bdem::fem
