#pragma once
// Runs a case end to end: model from its parts, the test's walls and pins, the static solve, the
// test's measurements; and writes DIR/result.h5, DIR/result.xdmf and DIR/summary.json.
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <tuple>

#include "drivers/UcsTest.hpp"
#include "io/CaseFile.hpp"
#include "model/Model.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {

class OutputSet;

using Clock = std::chrono::steady_clock;
/// Wall seconds since t (the `seconds` fields of the summaries).
inline double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

struct StaticRun {
  Model model;
  StaticResult result;
  UcsPoints points{};
  UcsMeasures measures;
  nlohmann::json summary;
};

/// The parts both solvers share: the model with the test's walls, the test, and its unknowns
/// (the pins that remove rigid modes hold the same DOFs in both).
struct PreparedUcs {
  Model model;
  UcsTest ucs;
  DofMap dofs;
  double packing_seconds = 0, bonds_seconds = 0;
};

/// The packing and bond network of the last case prepared, kept so that a sweep over values that
/// leave them unchanged (stiffness, dWR, wall load) neither regenerates the packing nor re-forms
/// the bonds; a CN sweep regenerates only the bonds.
struct GeometryCache {
  std::optional<PackingConfig> packing_key;
  Particles packing; ///< as built, before rattlers are removed
  std::optional<PackingConfig> piece_key;
  PackingPiece piece; ///< under mpirun: this rank's share of the packing, as built
  std::optional<std::tuple<double, std::optional<double>, std::string>> network_key;
  Model network; ///< particles, bonds, bond_gap, rattlers_removed
  int packings_built = 0, networks_formed = 0;
  double seconds = 0; ///< spent building packings and forming networks
};

/// With `distribute` under mpirun the model comes as this rank's part, built by parts (a
/// lattice without the whole lattice; other packings built whole, then bonded by parts), with
/// the walls and pins set on it collectively; bonds.floppy = "remove" builds the whole model.
/// Which commands run a test of this type, for a command that does not.
std::string test_runs_where(const std::string& type);
PreparedUcs prepare_ucs(const CaseConfig& c, GeometryCache* cache = nullptr,
                        bool distribute = false);

/// The packing and its bonds with their law (no test yet), through the cache when given.
Model build_network(const CaseConfig& c, GeometryCache* cache, double& t_packing, double& t_bonds);
/// bonds.floppy = "remove" for any test (Test: apply(Model&), dofs(const Model&)).
template <class Test>
void remove_floppy(const CaseConfig& c, Model& m, const Test& test, DofMap& dofs);

/// What consecutive static solves share: the geometry and the solver with its symbolic analysis
/// (reused while the stiffness pattern stays the same).
struct StaticSession {
  GeometryCache geometry;
  std::unique_ptr<LinearSolver> solver;
  SolverOptions options;
};

/// The `parameters` of every summary: the bond law, dGap, the walls and the load.
nlohmann::json run_parameters(const CaseConfig& c, const Model& m);

/// Summary fields every run reports: the model, the parameters and the UCS reading.
nlohmann::json describe_run(const CaseConfig& c, const PreparedUcs& prep, const UcsMeasures& m);
/// Its two halves: the specimen (from the whole model, before any cut) and the UCS reading.
nlohmann::json describe_specimen(const CaseConfig& c, const PreparedUcs& prep);
void add_measures(const UcsMeasures& u, nlohmann::json& j);

/// The session's solver, made anew when the case asks for another backend or ordering.
LinearSolver& session_solver(const CaseConfig& c, StaticSession& session);
/// solve_static with the case's choice for mechanisms (bonds.floppy = "zero").
StaticResult solve_case(const CaseConfig& c, const Model& m, const DofMap& dofs,
                        LinearSolver& solver);
/// Summary fields of a solve: unknowns, wall reactions, solver, residuals, factor size.
void describe_solve(const Model& m, const StaticResult& r, const LinearSolver& solver,
                    nlohmann::json& j);
/// DIR/result.h5, result.xdmf and summary.json, with the summary's parameters attached, staged
/// together and committed at once (nothing of them replaces an earlier result unless all are
/// written).
void write_static_outputs(const CaseConfig& c, const Model& m, const StaticResult& r,
                          const std::string& out_dir, nlohmann::json& j);
/// result.h5 and result.xdmf of the solve staged in `set` (j gets its `outputs`), for a command
/// that commits them with outputs of its own (`bdem compare`).
void stage_static_result(const CaseConfig& c, const Model& m, const StaticResult& r, OutputSet& set,
                         nlohmann::json& j);

/// Solves the case; writes outputs into out_dir unless it is empty. Under mpirun with
/// `distribute`, the solve runs on each rank's part (cut_part) and the returned model is this
/// rank's part; the summary speaks for the whole. A caller that reads the whole model afterwards
/// passes distribute = false (every rank then keeps it).
StaticRun run_static_case(const CaseConfig& c, const std::string& out_dir,
                          StaticSession* session = nullptr, bool distribute = true);

} // namespace bdem
