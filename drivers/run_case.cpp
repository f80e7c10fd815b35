#include "drivers/run_case.hpp"

#include "drivers/loading/LoadingTest.hpp"
#include "drivers/packings/PackingStyle.hpp"
#include "drivers/remove_floppy.hpp"
#include "drivers/result_checks.hpp"
#include "io/Summary.hpp"
#include "parallel/petsc_runtime.hpp"
#include "partition/parts.hpp"

namespace bdem {

PreparedUcs prepare_ucs(const CaseConfig& c, GeometryCache* cache, bool distribute) {
  // The UCS's own driver: a case of another test is refused as a command that does not run
  // it refuses it.
  if (c.test.type != "ucs") find_loading_test(c.test.type).refuse(c);
  UcsTest test(c.test.displacement, c.wall_kn(),
               find_packing(c.packing.type).middle_row_y(c.packing, c.rows()));
  if (distribute && mpi_world_size() > 1 && c.bonds.floppy != "remove") {
    double t_packing = 0, t_bonds = 0;
    Model part = network_by_parts(c, cache, t_packing, t_bonds);
    test.apply(part);
    DofMap dofs = test.dofs(part);
    return {std::move(part), test, std::move(dofs), t_packing, t_bonds};
  }
  double t_packing = 0, t_bonds = 0;
  Model model = build_network(c, cache, t_packing, t_bonds);
  const UcsTest& ucs = test;
  ucs.apply(model);
  DofMap dofs = ucs.dofs(model);
  if (c.bonds.floppy == "remove") remove_floppy(c, model, ucs, dofs);
  return {std::move(model), ucs, std::move(dofs), t_packing, t_bonds};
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
  // A rank's part speaks for the whole model.
  const auto n = m.part.active() ? static_cast<std::size_t>(m.part.particles) : m.particles.size();
  const auto nb = m.part.active() ? static_cast<std::size_t>(m.part.bonds) : m.bonds.size();
  j["particles"] = n;
  j["bonds"] = nb;
  j["CN"] = contact_number(n, nb);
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

StaticRun run_static_case(const CaseConfig& c, const std::string& out_dir, StaticSession* session,
                          bool distribute) {
  StaticRun run;
  const auto t_start = Clock::now();
  StaticSession own;
  StaticSession& s = session ? *session : own;
  // One run alone keeps no copy of its geometry (at 1e7 particles the copy is gigabytes).
  PreparedUcs prep = prepare_ucs(c, session ? &s.geometry : nullptr, distribute);
  const UcsFrame frame = prep.ucs.frame(prep.model);
  run.points = frame.points;
  nlohmann::json j = describe_specimen(c, prep);
  // Under mpirun each rank keeps only its part of the model (its particles, their ghosts and
  // bonds) and the whole one goes before the matrix is built.
  if (distribute && mpi_world_size() > 1 && !prep.model.part.active()) {
    Model part = cut_part(prep.model, mpi_world_rank(), mpi_world_size());
    prep.dofs = part_dofs(prep.dofs, part.part);
    prep.model = std::move(part);
  }
  run.result = solve_case(c, prep.model, prep.dofs, s);
  const LinearSolver& solver = *s.solver;
  run.measures = prep.ucs.measure(frame, prep.model, run.result.u, run.result.reactions);

  const StaticResult& r = run.result;
  const Model& m = prep.model;
  add_measures(run.measures, j);
  describe_solve(m, r, solver, j);
  describe_choice(s, j);
  j["seconds"] = {{"packing", prep.packing_seconds},  {"bonds", prep.bonds_seconds},
                  {"assemble", r.assemble_seconds},   {"analyse", r.stats.analyse_seconds},
                  {"factor", r.stats.factor_seconds}, {"solve", r.stats.solve_seconds},
                  {"total", since(t_start)}};
  check_static_solve(r, residual_bound(solver));
  check_compression(run.measures, c.loads.gravity == 0);
  require_finite(j);
  if (!out_dir.empty()) write_static_outputs(c, m, r, out_dir, j);
  run.summary = std::move(j);
  run.model = std::move(prep.model);
  return run;
}

} // namespace bdem
