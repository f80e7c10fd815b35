#pragma once
// What every static test's run shares, whatever its walls and measures: the session consecutive
// solves reuse (geometry and solver), the solve with the case's choices, and the summary fields
// and files of a solve.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "assembly/DofMap.hpp"
#include "drivers/network.hpp"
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
};

/// The session's solver, made anew when the case asks for another backend or ordering.
LinearSolver& session_solver(const CaseConfig& c, StaticSession& session);
/// solve_static with the case's choice for mechanisms (bonds.floppy = "zero").
StaticResult solve_case(const CaseConfig& c, const Model& m, const DofMap& dofs,
                        LinearSolver& solver);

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
