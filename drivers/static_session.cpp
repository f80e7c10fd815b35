#include "drivers/static_session.hpp"

#include "assembly/MatrixFreeStiffness.hpp"
#include "drivers/packings/PackingStyle.hpp"
#include "interactions/law_registry.hpp"
#include "interactions/model_forces.hpp"
#include "io/OutputSet.hpp"
#include "io/ResultWriter.hpp"
#include "io/Summary.hpp"
#include "parallel/petsc_runtime.hpp"
#include "statics/matrix_free_solve.hpp"
#include "statics/nonsymmetric_solve.hpp"

namespace bdem {

nlohmann::json run_parameters(const CaseConfig& c, const Model& m) {
  nlohmann::json p = {{"dgap", m.bond_gap},
                      {"kn", c.bonds.kn},
                      {"ks_ratio", c.bonds.ks_ratio},
                      {"dwr", c.bonds.dwr},
                      {"shear_lever", c.bonds.shear_lever},
                      {"wall_kn", c.wall_kn()},
                      {"displacement", c.test.displacement}};
  if (c.bonds.target_cn) p["target_cn"] = *c.bonds.target_cn;
  find_packing(c.packing.type).describe(c.packing, p);
  // Another law than the default is named (the default's summaries stay as they were).
  if (c.bonds.law != BondLawParams{}.name) p["law"] = c.bonds.law;
  return p;
}

const CaseConfig& resolve_solver(const CaseConfig& c, const Model& m, const DofMap& dofs,
                                 StaticSession& s) {
  if (c.solver.type != "auto") {
    s.pick.reset();
    return c;
  }
  // What the choice depends on besides the values: the model's size and the keys it reads.
  const std::string key = std::to_string(dofs.size()) + " " + std::to_string(m.bonds.size()) + " " +
                          c.bonds.law + " " + c.bonds.dlsm_shear + " " + c.bonds.floppy + " " +
                          c.solver.ordering + " " + c.solver.operator_;
  if (!s.pick || s.pick_key != key) {
    s.pick = std::make_unique<SolverPick>(pick_solver(c, m, dofs, s.solves));
    s.pick_key = key;
    if (s.pick->analysed) { // CHOLMOD analysed for this K: the solve goes on from there
      s.solver = std::move(s.pick->analysed);
      s.options = {"cholmod", c.solver.ordering};
      s.pick_analysed = true;
    }
  }
  s.resolved = c;
  s.resolved.solver = s.pick->solver;
  return s.resolved;
}

StaticResult solve_case(const CaseConfig& c, const Model& m, const DofMap& dofs, StaticSession& s) {
  const CaseConfig& rc = resolve_solver(c, m, dofs, s);
  LinearSolver& solver = session_solver(rc, s);
  StaticResult r = solve_case(rc, m, dofs, solver);
  if (s.pick_analysed && r.analysis_reused) { // the pick's analysis was this solve's own
    r.analysis_reused = false;
    r.stats.analyse_seconds = solver.stats().analyse_seconds;
  }
  s.pick_analysed = false;
  return r;
}

void describe_choice(const StaticSession& s, nlohmann::json& j) {
  if (s.pick) j["solver_choice"] = describe_pick(*s.pick);
}

LinearSolver& session_solver(const CaseConfig& c, StaticSession& session) {
  if (c.solver.type == "auto")
    throw std::logic_error("session_solver: solver.type = \"auto\" is chosen by resolve_solver "
                           "first");
  const SolverOptions options{c.solver.type, c.solver.ordering};
  if (!session.solver || session.options.type != options.type ||
      session.options.ordering != options.ordering) {
    session.solver = make_solver(options);
    session.options = options;
  }
  return *session.solver;
}

StaticResult solve_case(const CaseConfig& c, const Model& m, const DofMap& dofs,
                        LinearSolver& solver) {
  // A law whose tangent is not symmetric (the DLSM's pair reading) is solved by UMFPACK's LU:
  // CHOLMOD and CG take symmetric systems only.
  if (!bond_law_style(m.law.name).bonds(m)->symmetric()) {
    if (c.solver.type != "cholmod")
      throw CaseError(c.file + ": bonds.dlsm_shear = \"" + c.bonds.dlsm_shear +
                      "\" gives a non-symmetric stiffness, which solver.type = \"" + c.solver.type +
                      "\" cannot take: leave solver.type out (UMFPACK's LU "
                      "solves it)");
    if (c.bonds.floppy != "error")
      throw CaseError(c.file + ": bonds.floppy = \"" + c.bonds.floppy +
                      "\" needs a symmetric stiffness; bonds.dlsm_shear = \"" + c.bonds.dlsm_shear +
                      "\" has none");
    UmfpackSolver lu;
    try {
      return solve_static_nonsymmetric(m, dofs, lu);
    } catch (const SingularSystem& e) {
      throw ModelError(std::string("the non-symmetric stiffness cannot be factored: ") + e.what());
    }
  }
  if (c.solver.operator_ == "matrix-free") {
    const std::string key = c.file + ": solver.operator = \"matrix-free\" ";
    if (c.solver.type != "petsc")
      throw CaseError(key + "needs solver.type = \"petsc\" (a Krylov solve on K's action; " +
                      c.solver.type + " factors an assembled K)");
    std::string why;
    if (!matrix_free_law(m, &why)) throw CaseError(key + "cannot take this case: " + why);
    if (c.bonds.floppy != "error")
      throw CaseError(key + "takes bonds.floppy = \"error\" only (a mechanism's diagnosis "
                            "needs the assembled K)");
    return solve_static_matrix_free(m, dofs, solver);
  }
  StaticOptions options;
  options.zero_mechanisms = c.bonds.floppy == "zero";
  return solve_static(m, dofs, solver, options);
}

void describe_solve(const Model& m, const StaticResult& r, const LinearSolver& solver,
                    nlohmann::json& j) {
  j["dofs"] = r.unknowns;
  j["walls"] = nlohmann::json::array();
  for (std::size_t w = 0; w < m.walls.size(); ++w)
    j["walls"].push_back({{"name", m.walls[w].name},
                          {"fx", r.reactions[w].fx},
                          {"fy", r.reactions[w].fy},
                          {"normal_force", r.reactions[w].normal}});
  j["solver"] = r.solver.empty() ? solver.name() : r.solver;
  if (r.matrix_free) j["operator"] = "matrix-free"; // the assembled path's summaries as they were
  if (!r.stability.empty()) j["stability"] = r.stability;
  j["ordering"] = r.stats.ordering;
  j["residual"] = r.residual;
  j["force_residual"] = r.force_residual;
  j["factor_nnz"] = r.stats.factor_nnz;
  j["factor_flops"] = r.stats.factor_flops;
  j["analysis_reused"] = r.analysis_reused;
  j["mechanism_particles"] = r.mechanism_particles;
  // Iterative backends only: a direct solve has neither.
  if (r.stats.iterations > 0 || solver.name() == "petsc") {
    j["iterations"] = r.stats.iterations;
    j["ksp_residual"] = r.stats.residual;
    // The check that the answer is unique (no mechanism), on the solve's preconditioner.
    j["mechanism_check"] = {{"iterations", r.stats.probe_iterations},
                            {"seconds", r.stats.probe_seconds}};
  }
  if (r.stats.mg_aggregates > 0)
    j["multigrid"] = {{"aggregates", r.stats.mg_aggregates},
                      {"coarse_rows", r.stats.mg_coarse_rows},
                      {"dropped_mode_columns", r.stats.mg_dropped_columns}};
}

void stage_static_result(const CaseConfig& c, const Model& m, const StaticResult& r, OutputSet& set,
                         nlohmann::json& j, const FemField* fem) {
  StaticOutput out;
  out.fem = fem;
  out.model = &m;
  out.displacement = r.u;
  out.bond_forces = bond_forces(m, r.u);
  for (const auto& [k, v] : j["parameters"].items()) {
    if (v.is_number())
      out.numeric_parameters[k] = v.get<double>();
    else if (v.is_string())
      out.text_parameters[k] = v.get<std::string>();
  }
  out.text_parameters["case"] = c.name;
  write_static_result(set, out);
  j["outputs"] = {{"result", "result.h5"}, {"xdmf", "result.xdmf"}};
}

void write_static_outputs(const CaseConfig& c, const Model& m, const StaticResult& r,
                          const std::string& out_dir, nlohmann::json& j) {
  // A whole model under MPI: every rank computed everything, rank 0 writes. A distributed one:
  // every rank writes its part of result.h5 (collectively), rank 0 the rest.
  if (!m.part.active() && !is_output_rank()) return;
  OutputSet set(out_dir);
  stage_static_result(c, m, r, set, j);
  set.write_json("summary.json", j);
  set.commit();
}

} // namespace bdem
