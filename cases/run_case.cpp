#include "cases/run_case.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>

#include "assembly/assemble_stiffness.hpp"
#include "cases/PunchTest.hpp"
#include "cases/build_model.hpp"
#include "io/ResultWriter.hpp"
#include "io/Summary.hpp"
#include "solvers/PetscSolver.hpp"
#include "solvers/diagnose_mechanism.hpp"
#include "solvers/petsc_runtime.hpp"

namespace bdem {

// bonds.floppy = "remove": factor the stiffness; while it has a mechanism, drop the particles the
// diagnosis finds moving in it (a generic start vector picks up the whole null space at once, so
// one or two rounds usually do) and re-form the bonds of the rest.
template <class Test>
void remove_floppy(const CaseConfig& c, Model& m, const Test& test, DofMap& dofs) {
  auto solver = make_solver({c.solver.type, c.solver.ordering});
  for (int round = 0; round < 100; ++round) {
    StiffnessAssembler a(m, dofs);
    a.assemble();
    const SymmetricMatrix& K = a.matrix();
    Mechanism mech;
    try {
      solver->analyse(K);
      solver->factor(K);
      if (!solver->suspect_singular()) return;
      mech = diagnose_mechanism(K, *solver);
    } catch (const SingularSystem&) {
      mech = diagnose_mechanism(K, *solver);
    }
    if (!mech.found) return;
    if (mech.particles.size() + 2 > m.particles.size())
      throw ModelError("bonds.floppy = \"remove\": every particle is floppy at this dGap (" +
                       mech.describe() + ")");
    m.floppy_removed += mech.particles.size();
    remove_particles(c, m, mech.particles);
    test.apply(m);
    dofs = test.dofs(m);
  }
  throw ModelError("bonds.floppy = \"remove\": mechanisms remain after 100 rounds of removal");
}
template void remove_floppy(const CaseConfig&, Model&, const UcsTest&, DofMap&);
template void remove_floppy(const CaseConfig&, Model&, const PunchTest&, DofMap&);

Model build_network(const CaseConfig& c, GeometryCache* cache, double& t_packing, double& t_bonds) {
  auto t = Clock::now();
  Model model;
  const bool same_packing = cache && cache->packing_key == c.packing;
  if (same_packing) {
    model.particles = cache->packing;
  } else {
    model.particles = build_packing(c.packing, c.rows());
    if (cache) {
      cache->packing_key.reset(); // invalid until both parts are stored
      cache->network_key.reset();
      cache->packing = model.particles;
      cache->packing_key = c.packing;
      ++cache->packings_built;
    }
  }
  t_packing = since(t);
  t = Clock::now();
  const auto network_key = std::make_tuple(c.dgap(), c.bonds.target_cn, c.bonds.rattlers);
  if (same_packing && cache->network_key == network_key) {
    model.particles = cache->network.particles;
    model.bonds = cache->network.bonds;
    model.bond_gap = cache->network.bond_gap;
    model.rattlers_removed = cache->network.rattlers_removed;
  } else {
    form_bonds(c, model);
    if (cache) {
      cache->network = model;
      cache->network_key = network_key;
      ++cache->networks_formed;
    }
  }
  t_bonds = since(t);
  if (cache) cache->seconds += t_packing + t_bonds;
  model.law = bond_law_params(c.bonds);
  return model;
}

PreparedUcs prepare_ucs(const CaseConfig& c, GeometryCache* cache) {
  if (c.test.type != "ucs")
    throw CaseError(c.file + ": test.type = \"" + c.test.type +
                    "\": this command runs the UCS test only (bdem static runs every test)");
  double t_packing = 0, t_bonds = 0;
  Model model = build_network(c, cache, t_packing, t_bonds);
  UcsTest ucs(c.test.displacement, c.wall_kn(),
              c.packing.type == "triangle" ? triangle_measure_row_y(c.packing.diameter, c.rows())
                                           : std::nan(""));
  ucs.apply(model);
  DofMap dofs = ucs.dofs(model);
  if (c.bonds.floppy == "remove") remove_floppy(c, model, ucs, dofs);
  return {std::move(model), ucs, std::move(dofs), t_packing, t_bonds};
}

nlohmann::json run_parameters(const CaseConfig& c, const Model& m) {
  nlohmann::json p = {{"dgap", m.bond_gap},
                      {"kn", c.bonds.kn},
                      {"ks_ratio", c.bonds.ks_ratio},
                      {"dwr", c.bonds.dwr},
                      {"shear_lever", c.bonds.shear_lever},
                      {"wall_kn", c.wall_kn()},
                      {"displacement", c.test.displacement}};
  if (c.bonds.target_cn) p["target_cn"] = *c.bonds.target_cn;
  return p;
}

nlohmann::json describe_run(const CaseConfig& c, const PreparedUcs& prep, const UcsMeasures& u) {
  nlohmann::json j = describe_specimen(c, prep);
  add_measures(u, j);
  return j;
}

nlohmann::json describe_specimen(const CaseConfig& c, const PreparedUcs& prep) {
  const Model& m = prep.model;
  const UcsPoints pt = prep.ucs.points(m);
  nlohmann::json j;
  j["case"] = c.name;
  j["file"] = c.file;
  j["particles"] = m.particles.size();
  j["bonds"] = m.bonds.size();
  j["CN"] = contact_number(m.particles.size(), m.bonds.size());
  j["width"] = prep.ucs.width(m);
  j["height"] = prep.ucs.height(m);
  j["measuring_points"] = {{"A", pt.A}, {"B", pt.B}, {"C", pt.C}, {"D", pt.D}};
  j["pinned_particle"] = prep.ucs.pinned_particle(m);
  j["parameters"] = run_parameters(c, m);
  j["parameters"]["N"] = c.packing.N;
  j["parameters"]["rows"] = c.rows();
  j["parameters"]["diameter"] = c.packing.diameter;
  j["parameters"]["density"] = c.packing.density;
  j["rattlers_removed"] = m.rattlers_removed;
  j["floppy_removed"] = m.floppy_removed;
  return j;
}

void add_measures(const UcsMeasures& u, nlohmann::json& j) {
  j["nu"] = u.nu;
  j["E"] = u.E;
  j["E_internal"] = u.E_internal;
  j["nu_fit"] = u.nu_fit;
  j["E_fit"] = u.E_fit;
  j["fit_particles"] = u.fit_particles;
  j["nu_plane_strain"] = u.nu_plane_strain;
  j["E_plane_strain"] = u.E_plane_strain;
  j["top_wall_force"] = u.force;
}

LinearSolver& session_solver(const CaseConfig& c, StaticSession& session) {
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
  j["solver"] = solver.name();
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
  }
}

void write_static_outputs(const CaseConfig& c, const Model& m, const StaticResult& r,
                          const std::string& out_dir, nlohmann::json& j) {
  // A whole model under MPI: every rank computed everything, rank 0 writes. A distributed one:
  // every rank writes its part of result.h5 (collectively), rank 0 the rest.
  if (!m.part.active() && !is_output_rank()) return;
  StaticOutput out;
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
  write_static_result(out_dir, out);
  j["outputs"] = {{"result", "result.h5"}, {"xdmf", "result.xdmf"}};
  if (!is_output_rank()) return;
  write_json_atomic((std::filesystem::path(out_dir) / "summary.json").string(), j);
}

StaticRun run_static_case(const CaseConfig& c, const std::string& out_dir, StaticSession* session,
                          bool distribute) {
  StaticRun run;
  const auto t_start = Clock::now();
  StaticSession own;
  StaticSession& s = session ? *session : own;
  // One run alone keeps no copy of its geometry (at 1e7 particles the copy is gigabytes).
  PreparedUcs prep = prepare_ucs(c, session ? &s.geometry : nullptr);
  const UcsFrame frame = prep.ucs.frame(prep.model);
  run.points = frame.points;
  nlohmann::json j = describe_specimen(c, prep);
  // Under mpirun each rank keeps only its part of the model (its particles, their ghosts and
  // bonds) and the whole one goes before the matrix is built.
  if (distribute && mpi_world_size() > 1) {
    Model part = cut_part(prep.model, mpi_world_rank(), mpi_world_size());
    prep.dofs = part_dofs(prep.dofs, part.part);
    prep.model = std::move(part);
  }
  LinearSolver& solver = session_solver(c, s);
  run.result = solve_case(c, prep.model, prep.dofs, solver);
  run.measures = prep.ucs.measure(frame, prep.model, run.result.u, run.result.reactions);

  const StaticResult& r = run.result;
  const Model& m = prep.model;
  add_measures(run.measures, j);
  describe_solve(m, r, solver, j);
  j["seconds"] = {{"packing", prep.packing_seconds},  {"bonds", prep.bonds_seconds},
                  {"assemble", r.assemble_seconds},   {"analyse", r.stats.analyse_seconds},
                  {"factor", r.stats.factor_seconds}, {"solve", r.stats.solve_seconds},
                  {"total", since(t_start)}};
  if (!out_dir.empty()) write_static_outputs(c, m, r, out_dir, j);
  run.summary = std::move(j);
  run.model = std::move(prep.model);
  return run;
}

} // namespace bdem
