#include "solvers/CholmodSolver.hpp"
#include "solvers/LinearSolver.hpp"

namespace bdem {

std::unique_ptr<LinearSolver> make_solver(const SolverOptions& o) {
  if (o.type == "cholmod") return std::make_unique<CholmodSolver>(o.ordering);
  throw std::invalid_argument("unknown solver type '" + o.type + "' (available: cholmod)");
}

} // namespace bdem
