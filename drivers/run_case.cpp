#include "drivers/run_case.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>

#include "assembly/assemble_stiffness.hpp"
#include "drivers/PunchTest.hpp"
#include "drivers/build_model.hpp"
#include "drivers/result_checks.hpp"
#include "interactions/model_forces.hpp"
#include "io/OutputSet.hpp"
#include "io/ResultWriter.hpp"
#include "io/Summary.hpp"
#include "model/TrianglePacking.hpp"
#include "parallel/petsc_runtime.hpp"
#include "partition/parts.hpp"
#include "solvers/PetscSolver.hpp"
#include "solvers/diagnose_mechanism.hpp"

namespace bdem {

// bonds.floppy = "remove": factor the stiffness; while it has a mechanism, drop the particles the
// diagnosis finds moving in it (a generic start vector picks up the whole null space at once, so
// one or two rounds usually do) and re-form the bonds of the rest.
//
// The rounds factor the whole matrix with CHOLMOD whatever backend solves the final model: the
// diagnosis needs a factor that flags a singular matrix (an iterative backend converges on a
// consistent singular system and flags nothing, so its rounds removed no disk and the solve
// after them met the same mechanism).
template <class Test>
void remove_floppy(const CaseConfig& c, Model& m, const Test& test, DofMap& dofs) {
  auto solver = make_solver({"cholmod", c.solver.ordering});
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
  set_bond_law(c.bonds, model);
  model.gravity = c.loads.gravity;
  return model;
}

namespace {
// bonds.rattlers on a rank's part, as connect() does on the whole model: every round drops the
// disks with fewer than two bonds (an owned disk's degree is exact here), all ranks' at once,
// until none is left; then the survivors take the ids the whole model's renumbering gives them.
void remove_rattlers_by_parts(const CaseConfig& c, Model& m) {
  Partition& P = m.part;
  std::vector<std::int64_t> gone; // whole ids, sorted
  for (;;) {
    const std::vector<int> deg = bond_degree(m.particles.size(), m.bonds);
    std::vector<double> loose;
    for (std::size_t k = 0; k < P.owned; ++k)
      if (deg[k] < 2) loose.push_back(static_cast<double>(P.global_id[k]));
    std::vector<double> all = mpi_allgatherv(loose);
    if (all.empty()) break;
    std::sort(all.begin(), all.end());
    if (c.bonds.rattlers == "error") {
      std::string ids;
      for (std::size_t k = 0; k < std::min<std::size_t>(10, all.size()); ++k)
        ids += (k ? ", " : "") + std::to_string(static_cast<long long>(all[k]));
      throw CaseError(c.file + ": bonds.rattlers = \"error\": " + std::to_string(all.size()) +
                      " particles have fewer than 2 bonds (first ids: " + ids + ")");
    }
    if (P.particles - static_cast<std::int64_t>(gone.size() + all.size()) < 2)
      throw CaseError(c.file + ": no particle keeps two bonds at this dGap");
    const auto dropped = [&](std::int64_t id) {
      return std::binary_search(all.begin(), all.end(), static_cast<double>(id));
    };
    // Keep the rest, owned first as before; their bonds with them.
    std::vector<std::int64_t> to(m.particles.size(), -1);
    Model kept;
    kept.part = P;
    kept.part.global_id.clear();
    std::size_t owned = 0;
    for (std::size_t k = 0; k < m.particles.size(); ++k) {
      if (dropped(P.global_id[k])) continue;
      to[k] = static_cast<std::int64_t>(kept.part.global_id.size());
      kept.part.global_id.push_back(P.global_id[k]);
      kept.particles.copy_from(m.particles, k);
      owned += k < P.owned;
    }
    kept.part.owned = owned;
    for (std::size_t b = 0; b < m.bonds.size(); ++b) {
      const auto i = to[m.bonds.i[b]], j = to[m.bonds.j[b]];
      if (i < 0 || j < 0) continue;
      kept.bonds.i.push_back(static_cast<std::int32_t>(i));
      kept.bonds.j.push_back(static_cast<std::int32_t>(j));
      kept.bonds.nx.push_back(m.bonds.nx[b]), kept.bonds.ny.push_back(m.bonds.ny[b]);
      kept.bonds.length.push_back(m.bonds.length[b]), kept.bonds.gap.push_back(m.bonds.gap[b]);
    }
    kept.bond_gap = m.bond_gap;
    m = std::move(kept);
    for (double id : all)
      gone.push_back(static_cast<std::int64_t>(id));
    std::sort(gone.begin(), gone.end());
  }
  if (gone.empty()) return;
  for (auto& id : m.part.global_id)
    id -= std::lower_bound(gone.begin(), gone.end(), id) - gone.begin();
  m.part.particles -= static_cast<std::int64_t>(gone.size());
  m.rattlers_removed = gone.size();
  // The specimen's bounds are those of the disks left.
  const Bounds mine = disk_bounds(m.particles);
  double ext[4] = {-mine.xmin, mine.xmax, -mine.ymin, mine.ymax};
  if (m.part.owned == 0) ext[0] = ext[1] = ext[2] = ext[3] = -INFINITY;
  mpi_max(ext, 4);
  m.part.bounds = {-ext[0], ext[1], -ext[2], ext[3]};
}

// Under mpirun a case is built by parts: no rank forms the whole bond network. A triangle
// lattice with a fixed dGap is generated by parts (lattice_part); any other packing is built as
// pieces spread over the ranks (through the cache), its dGap found over them when a CN is the
// target, and each rank's block bonded (piece_part). Removing floppy particles needs the whole
// model's factor: that case takes the whole-model path and is cut afterwards.
Model network_by_parts(const CaseConfig& c, GeometryCache* cache, double& t_packing,
                       double& t_bonds) {
  const int rank = mpi_world_rank(), ranks = mpi_world_size();
  auto t = Clock::now();
  Model m;
  if (c.packing.type == "triangle" && !c.bonds.target_cn) {
    TrianglePacking tp;
    tp.n = c.packing.N;
    tp.rows = c.rows();
    tp.diameter = c.packing.diameter;
    tp.density = c.packing.density;
    try {
      m = lattice_part(tp, c.dgap(), rank, ranks);
    } catch (const std::invalid_argument& e) {
      throw CaseError(std::string("packing: ") + e.what());
    }
    t_packing = since(t); // the lattice's bonds come with it
    t = Clock::now();
    if (cache) ++cache->packings_built; // made anew for every case, never whole
  } else {
    // The disks spread over the ranks (a random packing relaxed by strips across them), then
    // each rank's block bonded: neither the packing nor its network is ever whole on a rank.
    Exchange& ex = mpi_exchange();
    PackingPiece piece;
    if (cache && cache->piece_key == c.packing) {
      piece = cache->piece;
    } else {
      piece = build_piece(c.packing, c.rows(), ex);
      if (cache) {
        cache->piece_key.reset();
        cache->piece = piece;
        cache->piece_key = c.packing;
        ++cache->packings_built;
      }
    }
    t_packing = since(t);
    t = Clock::now();
    double dgap = c.dgap();
    if (c.bonds.target_cn) {
      try {
        dgap = gap_for_contact_number(piece, *c.bonds.target_cn, ex).gap;
      } catch (const std::invalid_argument& e) {
        throw CaseError(c.file + ": " + e.what());
      }
    }
    m = piece_part(piece, dgap, ex);
  }
  if (cache) { // bonded anew for every case: parts are cheap to bond, whole networks are not kept
    ++cache->networks_formed;
    cache->seconds += t_packing + since(t);
  }
  double bonds = static_cast<double>(m.part.bonds);
  mpi_sum(&bonds, 1);
  m.part.bonds = static_cast<std::int64_t>(bonds);
  remove_rattlers_by_parts(c, m);
  if (m.rattlers_removed > 0) { // their bonds went with them
    double left = 0;
    for (std::size_t b = 0; b < m.bonds.size(); ++b)
      left += static_cast<std::size_t>(m.bonds.i[b]) < m.part.owned;
    mpi_sum(&left, 1);
    m.part.bonds = static_cast<std::int64_t>(left);
  }
  t_bonds += since(t);
  set_bond_law(c.bonds, m);
  m.gravity = c.loads.gravity;
  return m;
}
} // namespace

std::string test_runs_where(const std::string& type) {
  if (type == "punch") return "the punch test runs with bdem static and bdem compare";
  if (type == "cutting" || type == "ucs_failure" || type == "brazilian")
    return "an explicit test (bonds breaking, walls that push only): run it with bdem explicit" +
           std::string(type == "cutting" ? "" : " or bdem strength");
  return "this command runs the UCS only";
}

PreparedUcs prepare_ucs(const CaseConfig& c, GeometryCache* cache, bool distribute) {
  if (c.test.type != "ucs")
    throw CaseError(c.file + ": test.type = \"" + c.test.type +
                    "\": " + test_runs_where(c.test.type));
  UcsTest test(c.test.displacement, c.wall_kn(),
               c.packing.type == "triangle" ? triangle_measure_row_y(c.packing.diameter, c.rows())
                                            : std::nan(""));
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

nlohmann::json run_parameters(const CaseConfig& c, const Model& m) {
  nlohmann::json p = {{"dgap", m.bond_gap},
                      {"kn", c.bonds.kn},
                      {"ks_ratio", c.bonds.ks_ratio},
                      {"dwr", c.bonds.dwr},
                      {"shear_lever", c.bonds.shear_lever},
                      {"wall_kn", c.wall_kn()},
                      {"displacement", c.test.displacement}};
  if (c.bonds.target_cn) p["target_cn"] = *c.bonds.target_cn;
  if (c.packing.type == "random") p["seed"] = c.packing.seed; // what makes the packing again
  // Another law than the default is named (the default's summaries stay as they were).
  if (c.bonds.law != BondLawParams{}.name) p["law"] = c.bonds.law;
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
                         nlohmann::json& j) {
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
  check_static_solve(r, residual_bound(solver));
  check_compression(run.measures, c.loads.gravity == 0);
  require_finite(j);
  if (!out_dir.empty()) write_static_outputs(c, m, r, out_dir, j);
  run.summary = std::move(j);
  run.model = std::move(prep.model);
  return run;
}

} // namespace bdem
