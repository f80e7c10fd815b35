#include "cases/run_case.hpp"

#include <chrono>
#include <filesystem>

#include "cases/build_model.hpp"
#include "io/ResultWriter.hpp"
#include "io/Summary.hpp"

namespace bdem {
namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}
} // namespace

StaticRun run_static_case(const CaseConfig& c, const std::string& out_dir) {
  StaticRun run;
  const auto t_start = Clock::now();
  auto t = Clock::now();
  run.model.particles = build_packing(c.packing, c.rows());
  const double t_packing = since(t);
  t = Clock::now();
  run.model.bonds = find_bonds(run.model.particles, c.dgap());
  const double t_bonds = since(t);
  run.model.law = bond_law_params(c.bonds);
  if (c.test.type != "ucs")
    throw CaseError(c.file + ": test.type: unknown test '" + c.test.type + "'");
  const UcsTest ucs(c.test.displacement, c.wall_kn(),
                    triangle_measure_row_y(c.packing.diameter, c.rows()));
  ucs.apply(run.model);
  const DofMap dofs = ucs.dofs(run.model);
  auto solver = make_solver({c.solver.type, c.solver.ordering});
  run.result = solve_static(run.model, dofs, *solver);
  run.points = ucs.points(run.model);
  run.measures = ucs.measure(run.model, run.result.u, run.result.reactions);

  const Model& m = run.model;
  const StaticResult& r = run.result;
  nlohmann::json j;
  j["case"] = c.name;
  j["file"] = c.file;
  j["particles"] = m.particles.size();
  j["bonds"] = m.bonds.size();
  j["dofs"] = r.unknowns;
  j["CN"] = contact_number(m.particles.size(), m.bonds.size());
  j["nu"] = run.measures.nu;
  j["E"] = run.measures.E;
  j["E_internal"] = run.measures.E_internal;
  j["nu_plane_strain"] = run.measures.nu_plane_strain;
  j["E_plane_strain"] = run.measures.E_plane_strain;
  j["top_wall_force"] = run.measures.force;
  j["walls"] = nlohmann::json::array();
  for (std::size_t w = 0; w < m.walls.size(); ++w)
    j["walls"].push_back({{"name", m.walls[w].name},
                          {"fx", r.reactions[w].fx},
                          {"fy", r.reactions[w].fy},
                          {"normal_force", r.reactions[w].normal}});
  j["width"] = ucs.width(m);
  j["height"] = ucs.height(m);
  j["measuring_points"] = {
      {"A", run.points.A}, {"B", run.points.B}, {"C", run.points.C}, {"D", run.points.D}};
  j["pinned_particle"] = ucs.pinned_particle(m);
  j["solver"] = solver->name();
  j["ordering"] = r.stats.ordering;
  j["residual"] = r.residual;
  j["force_residual"] = r.force_residual;
  j["factor_nnz"] = r.stats.factor_nnz;
  j["factor_flops"] = r.stats.factor_flops;
  j["parameters"] = {{"N", c.packing.N},
                     {"rows", c.rows()},
                     {"diameter", c.packing.diameter},
                     {"density", c.packing.density},
                     {"dgap", c.dgap()},
                     {"kn", c.bonds.kn},
                     {"ks_ratio", c.bonds.ks_ratio},
                     {"dwr", c.bonds.dwr},
                     {"shear_lever", c.bonds.shear_lever},
                     {"wall_kn", c.wall_kn()},
                     {"displacement", c.test.displacement}};
  j["seconds"] = {{"packing", t_packing},
                  {"bonds", t_bonds},
                  {"assemble", r.assemble_seconds},
                  {"analyse", r.stats.analyse_seconds},
                  {"factor", r.stats.factor_seconds},
                  {"solve", r.stats.solve_seconds},
                  {"total", since(t_start)}};
  if (!out_dir.empty()) {
    StaticOutput out;
    out.model = &m;
    out.displacement = r.u;
    out.bond_forces = bond_forces(m, r.u);
    for (const auto& [k, v] : j["parameters"].items()) {
      if (v.is_number())
        out.numeric_parameters[k] = v.get<double>();
      else
        out.text_parameters[k] = v.get<std::string>();
    }
    out.text_parameters["case"] = c.name;
    write_static_result(out_dir, out);
    j["outputs"] = {{"result", "result.h5"}, {"xdmf", "result.xdmf"}};
    write_json_atomic((std::filesystem::path(out_dir) / "summary.json").string(), j);
  }
  run.summary = std::move(j);
  return run;
}

} // namespace bdem
