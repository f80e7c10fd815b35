#pragma once
// solver.type = "auto" for a built model: what the PETSc path cannot take, the model's size, and
// where the size alone does not settle it, CHOLMOD's symbolic analysis of the assembled K
// (solvers/solver_choice decides). The analysed CHOLMOD is kept for the solve when it wins.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "assembly/DofMap.hpp"
#include "io/CaseFile.hpp"
#include "model/Model.hpp"
#include "solvers/LinearSolver.hpp"
#include "solvers/solver_choice.hpp"

namespace bdem {

struct SolverPick {
  SolverConfig solver; ///< the case's solver settings with the type chosen (and the operator)
  SolverChoice choice; ///< what was chosen and why
  int threads = 1;     ///< the chosen path's threads (PETSc: OpenMP; CHOLMOD: the BLAS's)
  double seconds = 0;  ///< the pick's own time (the analysis and the assembly it needed)
  /// CHOLMOD analysed for the model's K when the choice needed it and took CHOLMOD: the solve
  /// reuses this analysis (its first solve then counts as having analysed).
  std::unique_ptr<LinearSolver> analysed;
};

/// Why the PETSc path cannot solve this case, or "" when it can.
std::string petsc_refusal(const CaseConfig& c, const Model& m);

/// The choice for a case with solver.type = "auto" on the model m with unknowns dofs, for
/// `solves` solves sharing the pattern.
SolverPick pick_solver(const CaseConfig& c, const Model& m, const DofMap& dofs, long solves = 1);

/// The type for a solve that has no model to weigh (the FEM reference of `bdem compare`): the
/// case's, or for "auto", PETSc under mpirun and CHOLMOD otherwise.
std::string solver_type_without_model(const CaseConfig& c);

/// summary.json's `solver_choice`: {"chosen", "why", "threads",
/// "operator", "predicted_seconds", "seconds"} (those that apply).
nlohmann::json describe_pick(const SolverPick& p);

} // namespace bdem
