#include "solvers/CholmodSolver.hpp"
#include "solvers/LinearSolver.hpp"
#include "solvers/PetscSolver.hpp"

namespace bdem {

std::unique_ptr<LinearSolver> make_solver(const SolverOptions& o) {
  if (o.type == "cholmod") return std::make_unique<CholmodSolver>(o.ordering);
  // PETSc's orderings (if any) come from its own options: solver.ordering does not apply.
  if (o.type == "petsc") return std::make_unique<PetscSolver>();
  if (o.type == "auto")
    throw std::invalid_argument("solver type 'auto' is chosen for each model before a solver is "
                                "made (drivers/solver_pick)");
  throw std::invalid_argument("unknown solver type '" + o.type + "' (available: cholmod, petsc)");
}

} // namespace bdem
