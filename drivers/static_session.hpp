#pragma once
// What every static test's run shares, whatever its walls and measures: the session consecutive
// solves reuse (geometry and solver), the solve with the case's choices, and the summary fields
// and files of a solve.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "assembly/DofMap.hpp"
#include "drivers/network.hpp"
#include "drivers/solver_pick.hpp"
#include "io/CaseFile.hpp"
#include "model/Model.hpp"
#include "solvers/LinearSolver.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {

struct FemField;

class OutputSet;

/// What consecutive static solves share: the geometry and the solver with its symbolic analysis
/// (reused while the stiffness pattern stays the same).
struct StaticSession {
  GeometryCache geometry;
  std::unique_ptr<LinearSolver> solver;
  SolverOptions options;
  /// solver.type = "auto": the last choice, kept while the model keeps its unknowns and bonds
  /// and the case the keys the choice reads (`pick_key`; a sweep's points), and the case it
  /// resolved (`resolved`: the chosen type).
  std::unique_ptr<SolverPick> pick;
  CaseConfig resolved;
  std::string pick_key;
  /// The pick analysed K with CHOLMOD for the next solve: that solve reports the analysis as
  /// its own (not reused).
  bool pick_analysed = false;
  /// Solves expected to share the pattern (a sweep's points), weighed by the choice.
  long solves = 1;
};

/// The case as solved on m: solver.type = "auto" chosen for the model (pick_solver), any other
/// as it is. The reference lives in the session until the next call.
const CaseConfig& resolve_solver(const CaseConfig& c, const Model& m, const DofMap& dofs,
                                 StaticSession& session);
/// The session's solver, made anew when the case asks for another backend or ordering. The
/// case's solver.type must be chosen already (resolve_solver).
LinearSolver& session_solver(const CaseConfig& c, StaticSession& session);
/// solve_static with the case's choice for mechanisms (bonds.floppy = "zero"). The case's
/// solver.type must be chosen already.
StaticResult solve_case(const CaseConfig& c, const Model& m, const DofMap& dofs,
                        LinearSolver& solver);
/// The solve of a case in a session: its solver chosen (resolve_solver), made (session_solver)
/// and solved with (solve_case); the solver is then *session.solver.
StaticResult solve_case(const CaseConfig& c, const Model& m, const DofMap& dofs,
                        StaticSession& session);
/// summary.json's `solver_choice` when solver.type = "auto" chose the session's solver.
void describe_choice(const StaticSession& session, nlohmann::json& j);

/// The `parameters` of every summary: the bond law, dGap, the walls and the load, and what
/// makes the packing again (PackingStyle::describe).
nlohmann::json run_parameters(const CaseConfig& c, const Model& m);
/// Summary fields of a solve: unknowns, wall reactions, solver, residuals, factor size.
void describe_solve(const Model& m, const StaticResult& r, const LinearSolver& solver,
                    nlohmann::json& j);
/// DIR/result.h5, result.xdmf and summary.json, with the summary's parameters attached, staged
/// together and committed at once (nothing of them replaces an earlier result unless all are
/// written).
void write_static_outputs(const CaseConfig& c, const Model& m, const StaticResult& r,
                          const std::string& out_dir, nlohmann::json& j);
/// result.h5 and result.xdmf of the solve staged in `set` (j gets its `outputs`), for a command
/// that commits them with outputs of its own (`bdem compare`, whose FEM field `fem` goes into the
/// same files).
void stage_static_result(const CaseConfig& c, const Model& m, const StaticResult& r, OutputSet& set,
                         nlohmann::json& j, const FemField* fem = nullptr);

} // namespace bdem
