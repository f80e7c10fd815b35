#include "drivers/run_ucs3d.hpp"

#include "drivers/Ucs3dTest.hpp"
#include "drivers/build_model.hpp"
#include "drivers/loading/report.hpp"
#include "drivers/network.hpp"
#include "drivers/result_checks.hpp"
#include "drivers/static_session.hpp"
#include "drivers/ucs3d_parts.hpp"
#include "drivers/wall_clock.hpp"
#include "model/CubicPacking.hpp"
#include "parallel/petsc_runtime.hpp"
#include "reference/HyperElastic.hpp"
#include "reference/HyperElastic3d.hpp"

namespace bdem {

PreparedUcs3d prepare_ucs3d(const CaseConfig& c) {
  refuse_ucs3d_under_mpirun(c);
  if (c.bonds.floppy != "error")
    throw CaseError(c.file + ": bonds.floppy = \"" + c.bonds.floppy +
                    "\" is for 2D bond networks; the 3D lattice's DLSM bonds leave no floppy "
                    "particles (leave bonds.floppy = \"error\")");
  double t_packing = 0, t_bonds = 0;
  Model m = build_network(c, nullptr, t_packing, t_bonds);
  const Ucs3dTest test(c.test.displacement, c.wall_kn(), c.test.plane == "strain");
  test.apply(m);
  DofMap dofs = test.dofs(m);
  return PreparedUcs3d{std::move(m), test, std::move(dofs), t_packing, t_bonds};
}

nlohmann::json describe_ucs3d(const CaseConfig& c, const PreparedUcs3d& prep,
                              const Ucs3dMeasures& u) {
  const Model& m = prep.model;
  const Ucs3dTest& test = prep.test;
  const bool plane_strain = test.plane_strain();
  const Ucs3dPoints pt = test.points(m);
  const Box3 box = sphere_bounds(m.particles);

  nlohmann::json j;
  j["case"] = c.name;
  j["file"] = c.file;
  j["dimension"] = 3;
  j["particles"] = m.particles.size();
  j["bonds"] = m.bonds.size();
  j["CN"] = contact_number(m.particles.size(), m.bonds.size());
  j["width"] = box.extent(0);
  j["height"] = box.extent(1);
  j["depth"] = box.extent(2);
  j["plane"] = c.test.plane;
  j["measuring_points"] = {{"A", pt.A}, {"B", pt.B}, {"C", pt.C}, {"D", pt.D}};
  const std::vector<int> pins = test.pinned_particles(m);
  j["pinned_particles"] =
      plane_strain ? nlohmann::json::array({pins[0]}) : nlohmann::json::array({pins[0], pins[1]});
  j["parameters"] = run_parameters(c, m);
  const bool lattice = c.packing.type == "cubic";
  if (lattice) {
    j["parameters"]["nx"] = c.packing.nx;
    j["parameters"]["ny"] = c.packing.ny;
    j["parameters"]["nz"] = c.packing.nz;
    j["parameters"]["diameter"] = c.packing.diameter;
  } else {
    j["parameters"]["file"] = c.packing.file;
    j["parameters"]["gap"] = m.bond_gap;
  }
  j["parameters"]["density"] = c.packing.density;
  j["parameters"]["plane"] = c.test.plane;
  j["nu"] = u.nu;
  j["E"] = u.E;
  j["E_internal"] = u.E_internal;
  j["nu_fit"] = u.nu_fit;
  j["nu_fit_z"] = u.nu_fit_z;
  j["E_fit"] = u.E_fit;
  j["fit_strain"] = {u.fit_strain[0], u.fit_strain[1], u.fit_strain[2]};
  j["fit_particles"] = u.fit_particles;
  j["top_wall_force"] = u.force;
  // The 3D constants the readings give: themselves with free faces; by Eq. 31-32 in plane
  // strain, where the in-plane response is that of nu / (1 - nu) and E / (1 - nu^2).
  const auto nu3 = [&](double v) { return plane_strain ? v / (1 + v) : v; };
  const auto E3 = [&](double E, double v) {
    return plane_strain ? E * (1 + 2 * v) / ((1 + v) * (1 + v)) : E;
  };
  j["material"] = {{"nu", nu3(u.nu)},
                   {"E", E3(u.E, u.nu)},
                   {"nu_fit", nu3(u.nu_fit)},
                   {"E_fit", E3(u.E_fit, u.nu_fit)}};
  if (!lattice) return j;
  // The lattice's affine theory (Cubic-II: alpha = 15 / d, Eq. 21-23).
  const double ratio = c.bonds.ks_ratio, alpha = CubicPacking{1, 1, 1, c.packing.diameter}.alpha();
  j["affine_theory"] = {
      {"alpha", alpha}, {"nu", affine_nu_3d(ratio)}, {"E", affine_E_3d(alpha, c.bonds.kn, ratio)}};
  return j;
}

void check_ucs3d_reading(const CaseConfig& c, const Ucs3dMeasures& u) {
  if (c.loads.gravity == 0 && !(u.force > 0 && u.E > 0))
    throw ResultError(c.file + ": the pressed block does not push back (top-platen force " +
                      std::to_string(u.force) + " N): no elastic reading");
}

nlohmann::json run_ucs3d_static(const CaseConfig& c, const std::string& out_dir) {
  return run_ucs3d_static_solve(c, out_dir).summary;
}

Ucs3dStaticRun run_ucs3d_static_solve(const CaseConfig& c, const std::string& out_dir) {
  const auto t_start = Clock::now();
  const PreparedUcs3d prep = prepare_ucs3d(c);
  const Model& m = prep.model;
  StaticSession session;
  // Under mpirun each rank solves its slab's part; the result is the whole model's.
  const CaseConfig& rc = resolve_solver(c, m, prep.dofs, session);
  StaticResult r = mpi_world_size() > 1
                       ? solve_ucs3d_by_parts(rc, m, prep.dofs, session_solver(rc, session))
                       : solve_case(c, m, prep.dofs, session);
  const LinearSolver& solver = *session.solver;
  const Ucs3dMeasures u = prep.test.measure(m, r.u, r.reactions);
  nlohmann::json j = describe_ucs3d(c, prep, u);
  describe_solve(m, r, solver, j);
  describe_choice(session, j);
  j["seconds"] = {{"packing", prep.packing_seconds},  {"bonds", prep.bonds_seconds},
                  {"assemble", r.assemble_seconds},   {"analyse", r.stats.analyse_seconds},
                  {"factor", r.stats.factor_seconds}, {"solve", r.stats.solve_seconds},
                  {"total", since(t_start)}};
  if (r.matrix_free) j["seconds"]["checks"] = r.check_seconds; // the interactions' action
  check_static_solve(r, residual_bound(solver));
  check_ucs3d_reading(c, u);
  require_finite(j);
  if (!out_dir.empty()) write_static_outputs(c, m, r, out_dir, j);
  return Ucs3dStaticRun{std::move(r.u), u, std::move(j)};
}

std::string ucs3d_readings_report(const CaseConfig& c, const nlohmann::json& j) {
  const auto num = [&](const char* k) { return j[k].get<double>(); };
  std::string t = printf_string("  nu (Eq. 29)         %.6f\n", num("nu"));
  t += printf_string("  E (Eq. 30)          %.6e Pa\n", num("E"));
  t += printf_string("  E_internal (C-D)    %.6e Pa\n", num("E_internal"));
  t += printf_string("  nu_fit, E_fit       %.6f   %.6e Pa (strain fit, %d interior particles; "
                     "nu_fit_z %.6f)\n",
                     num("nu_fit"), num("E_fit"), j["fit_particles"].get<int>(), num("nu_fit_z"));
  const auto& mat = j["material"];
  if (c.test.plane == "strain")
    t += printf_string("  3D constants (Eq. 31-32): nu %.6f, E %.6e Pa; nu_fit %.6f, E_fit %.6e "
                       "Pa\n",
                       mat["nu"].get<double>(), mat["E"].get<double>(), mat["nu_fit"].get<double>(),
                       mat["E_fit"].get<double>());
  if (j.contains("affine_theory")) {
    const auto& a = j["affine_theory"];
    t += printf_string("  affine theory       nu %.6f (Eq. 23)   E %.6e Pa (Eq. 21, alpha = 15/d "
                       "= %.6g)\n",
                       a["nu"].get<double>(), a["E"].get<double>(), a["alpha"].get<double>());
  }
  t += printf_string("  top-platen force    %.6e N\n", num("top_wall_force"));
  if (c.loads.gravity > 0)
    t += printf_string("  (loads.gravity = %g m/s^2: these readings include the spheres' weight; "
                       "Eq. 29-30 assume the platen's load alone)\n",
                       c.loads.gravity);
  return t;
}

std::string ucs3d_report(const CaseConfig& c, const nlohmann::json& j) {
  const auto num = [&](const char* k) { return j[k].get<double>(); };
  std::string t = printf_string(
      "case %s: 3D, %zu particles, %zu bonds (CN %.4f), %ld unknowns, plane %s\n", c.name.c_str(),
      j["particles"].get<std::size_t>(), j["bonds"].get<std::size_t>(), num("CN"),
      j["dofs"].get<long>(), c.test.plane.c_str());
  t += ucs3d_readings_report(c, j);
  t += printf_string("  solver %s (%s), residual %.2e\n", j["solver"].get<std::string>().c_str(),
                     j["ordering"].get<std::string>().c_str(), num("residual"));
  if (j.contains("iterations"))
    t += printf_string("  iterations %d, KSP residual %.2e\n", j["iterations"].get<int>(),
                       j["ksp_residual"].get<double>());
  const auto& s = j["seconds"];
  t +=
      printf_string("  seconds: assemble %.3f, analyse %.3f, factor %.3f, solve %.3f, total %.3f\n",
                    s["assemble"].get<double>(), s["analyse"].get<double>(),
                    s["factor"].get<double>(), s["solve"].get<double>(), s["total"].get<double>());
  return t;
}

} // namespace bdem
