#include "drivers/run_punch.hpp"

#include <algorithm>
#include <cmath>

#include "drivers/Ucs3dTest.hpp"
#include "drivers/build_model.hpp"
#include "drivers/loading/LoadingTest.hpp"
#include "drivers/remove_floppy.hpp"
#include "drivers/result_checks.hpp"
#include "parallel/petsc_runtime.hpp"
#include "partition/parts.hpp"

namespace bdem {

PunchTest make_punch_test(const CaseConfig& c, const Model& m) {
  const Bounds b = disk_bounds(m.particles);
  // A punch at least as wide as the specimen is a platen over the whole top: the UCS loading.
  const double width = std::min(c.test.punch_width.value_or(0.2 * b.width()), b.width());
  return PunchTest(c.test.displacement, c.wall_kn(), width,
                   c.test.punch_center.value_or(std::nan("")), c.test.supports);
}

void refuse_punch_3d(const CaseConfig& c) {
  if (mpi_world_size() > 1)
    throw CaseError(c.file + ": test.type = \"punch\" on a 3D model (packing.type = \"" +
                    c.packing.type +
                    "\") runs on one process; under mpirun a 3D case runs its UCS only "
                    "(bdem static, calibrate)");
  if (c.bonds.floppy != "error")
    throw CaseError(c.file + ": bonds.floppy = \"" + c.bonds.floppy +
                    "\" is for 2D bond networks; the 3D lattice's DLSM bonds leave no floppy "
                    "particles (leave bonds.floppy = \"error\")");
  // Free z faces would make it a 3D problem of a block nz spheres deep: no 2D reference (neither
  // the plane-stress FEM, which holds for a plate much thinner than the punch, whose few layers
  // would all be the softer surface layer, nor the plane-strain one) describes it.
  if (c.test.plane != "strain")
    throw CaseError(c.file + ": test.plane = \"" + c.test.plane +
                    "\": the punch of a 3D model runs in plane strain only (test.plane = "
                    "\"strain\", uz = 0 on every particle, Sec. 3.3.2); with free z faces it is a "
                    "3D problem that no 2D reference describes");
}

PunchRun run_punch_case(const CaseConfig& c, const std::string& out_dir, StaticSession* session,
                        bool distribute) {
  // The punch's own driver: a case of another test is refused as a command that does not run
  // it refuses it.
  if (c.test.type != "punch") find_loading_test(c.test.type).refuse(c);
  const auto t_start = Clock::now();
  const bool three_d = case_dimension(c) == 3;
  if (three_d) refuse_punch_3d(c);
  StaticSession own;
  StaticSession& s = session ? *session : own;
  double t_packing = 0, t_bonds = 0;
  PunchRun run;
  run.model = build_network(c, session ? &s.geometry : nullptr, t_packing, t_bonds);
  Model& m = run.model;
  const PunchTest punch = make_punch_test(c, m);
  punch.apply(m);
  DofMap dofs = punch.dofs(m);
  // Plane strain (Sec. 3.3.2): the out-of-plane displacement held at zero on every particle.
  if (three_d)
    for (std::size_t k = 0; k < m.particles.size(); ++k)
      dofs.pin(static_cast<int>(k), m.layout.translation(2));
  if (c.bonds.floppy == "remove") remove_floppy(c, m, punch, dofs);
  run.xa = punch.xa(m);
  run.xb = punch.xb(m);
  run.pinned_particle = punch.pinned_particle(m);
  const Bounds b = disk_bounds(m.particles);
  nlohmann::json j;
  j["case"] = c.name;
  j["file"] = c.file;
  j["test"] = "punch";
  j["particles"] = m.particles.size();
  j["bonds"] = m.bonds.size();
  j["CN"] = contact_number(m.particles.size(), m.bonds.size());
  // Under mpirun each rank keeps its part of the model (walls and pins set on the whole).
  if (distribute && mpi_world_size() > 1) {
    Model part = cut_part(m, mpi_world_rank(), mpi_world_size());
    dofs = part_dofs(dofs, part.part);
    m = std::move(part);
  }
  run.result = solve_case(c, m, dofs, s);
  const LinearSolver& solver = *s.solver;
  run.measures = punch.measure(m, run.result.u, run.result.reactions);

  j["punch_force"] = run.measures.force;
  j["punch_mean_settlement"] = run.measures.mean_settlement;
  j["punch_contacts"] = run.measures.contacts;
  j["punch"] = {{"xa", run.xa}, {"xb", run.xb}, {"displacement", c.test.displacement}};
  j["supports"] = c.test.supports;
  j["pinned_particle"] = run.pinned_particle;
  j["width"] = b.width();
  j["height"] = b.height();
  if (three_d) {
    // The reaction of the whole depth (N) and per unit depth (N/m), which the 2D FEM gives.
    const double depth = sphere_bounds(m.particles).extent(2);
    j["dimension"] = 3;
    j["depth"] = depth;
    j["plane"] = c.test.plane;
    j["punch_force_per_depth"] = run.measures.force / depth;
  }
  j["parameters"] = run_parameters(c, m);
  j["rattlers_removed"] = m.rattlers_removed;
  j["floppy_removed"] = m.floppy_removed;
  describe_solve(m, run.result, solver, j);
  describe_choice(s, j);
  const StaticResult& r = run.result;
  j["seconds"] = {{"packing", t_packing},
                  {"bonds", t_bonds},
                  {"assemble", r.assemble_seconds},
                  {"analyse", r.stats.analyse_seconds},
                  {"factor", r.stats.factor_seconds},
                  {"solve", r.stats.solve_seconds},
                  {"total", since(t_start)}};
  check_static_solve(r, residual_bound(solver));
  // The punch presses down: the specimen pushes back (its work F U = u^T K u > 0).
  if (!(run.measures.force > 0))
    throw ResultError("the punch pressed the specimen but its force reads " +
                      std::to_string(run.measures.force) +
                      " N/m (must be > 0): the solution lost its digits; nothing was written");
  require_finite(j);
  if (!out_dir.empty()) write_static_outputs(c, m, r, out_dir, j);
  run.summary = std::move(j);
  return run;
}

} // namespace bdem
