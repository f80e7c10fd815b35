#include "drivers/static_start.hpp"

#include <chrono>
#include <cmath>

#include "assembly/DofMap.hpp"
#include "explicit/ExplicitSolver.hpp"
#include "interactions/bonded_disk.hpp"
#include "interactions/model_forces.hpp"
#include "solvers/LinearSolver.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {
namespace {

// A disk against a segment wall, as a planar spring along the normal from the segment's nearest
// point: compression kn (overlap0 - n . u), which a wall "displaced" by overlap0 along n gives.
struct Press {
  int wall, disk;
  double nx, ny, overlap0;
};

std::vector<Press> candidates(const Model& m, double reach) {
  std::vector<Press> out;
  const Particles& P = m.particles;
  for (std::size_t w = 0; w < m.segments.size(); ++w) {
    const SegmentWall& s = m.segments[w];
    for (std::size_t k = 0; k < P.size(); ++k) {
      double qx, qy;
      nearest_on_segment(s.ax, s.ay, s.bx, s.by, P.x[k], P.y[k], qx, qy);
      const double d = std::hypot(P.x[k] - qx, P.y[k] - qy);
      if (!(d > 0) || d > P.radius[k] + reach) continue;
      out.push_back({static_cast<int>(w), static_cast<int>(k), (P.x[k] - qx) / d, (P.y[k] - qy) / d,
                     P.radius[k] - d});
    }
  }
  return out;
}

} // namespace

StaticStart static_start(const CaseConfig& c, const Model& m) {
  const auto t0 = std::chrono::steady_clock::now();
  StaticStart out;
  const std::size_t n = m.particles.size();
  double rmax = 0;
  for (double r : m.particles.radius)
    rmax = std::max(rmax, r);
  // Disks within a radius of a wall may come to press it; the rest stay clear of it.
  const std::vector<Press> near = candidates(m, rmax);
  std::vector<char> on(near.size());
  bool any_load = m.gravity != 0;
  for (std::size_t k = 0; k < near.size(); ++k) {
    on[k] = near[k].overlap0 >= 0;
    any_load |= near[k].overlap0 > 0;
  }
  const auto nc = static_cast<std::size_t>(m.layout.components);
  out.u.assign(nc * n, 0.0);
  if (!any_load) { // nothing loads it: the reference is the equilibrium
    out.forces = bond_forces(m, out.u);
    return out;
  }
  Model sm;
  sm.particles = m.particles;
  sm.bonds = m.bonds;
  sm.law = m.law;
  sm.layout = m.layout;
  sm.gravity = m.gravity;
  // Mechanisms get zero amplitude here, by refining with a factor: solver.type = "auto" takes
  // CHOLMOD (drivers/solver_pick: PETSc's path does not).
  auto solver =
      make_solver({c.solver.type == "auto" ? "cholmod" : c.solver.type, c.solver.ordering});
  StaticOptions opt;
  opt.zero_mechanisms = true;
  const DofMap dofs = model_unknowns(m);
  for (out.rounds = 1; out.rounds <= 50; ++out.rounds) {
    sm.walls.clear();
    sm.wall_contacts.clear();
    for (std::size_t k = 0; k < near.size(); ++k) {
      if (!on[k]) continue;
      const Press& p = near[k];
      Wall w;
      w.name = m.segments[p.wall].name;
      w.nx = p.nx, w.ny = p.ny;
      w.kn = m.segments[p.wall].kn;
      w.ux = p.overlap0 * p.nx, w.uy = p.overlap0 * p.ny;
      sm.walls.push_back(w);
      sm.wall_contacts.push_back({static_cast<int>(sm.walls.size() - 1), p.disk});
    }
    const StaticResult r = solve_static(sm, dofs, *solver, opt);
    out.u = r.u;
    out.force_residual = r.force_residual;
    bool changed = false;
    for (std::size_t k = 0; k < near.size(); ++k) {
      const Press& p = near[k];
      const double press = p.overlap0 - (p.nx * out.u[nc * p.disk] + p.ny * out.u[nc * p.disk + 1]);
      const bool now = press > 0;
      changed |= now != static_cast<bool>(on[k]);
      on[k] = now;
    }
    if (!changed) break;
  }
  if (out.rounds > 50)
    throw ModelError("explicit.start = \"static\": the disks pressing the walls did not settle "
                     "in 50 solves");
  for (char o : on)
    out.wall_contacts += o != 0;
  out.forces = bond_forces(m, out.u);
  if (m.law.breakable()) {
    const BondedDiskLaw law(m.law);
    for (std::size_t b = 0; b < m.bonds.size(); ++b) {
      const int i = m.bonds.i[b], j = m.bonds.j[b];
      const double w = 2 * std::min(m.particles.radius[i], m.particles.radius[j]);
      out.overstressed += law.breaks(law.frame(m, b), out.forces[b], w) != BondBreak::none;
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

nlohmann::json begin_run(const CaseConfig& c, const Model& m, ExplicitSolver& s, bool resumed) {
  if (c.explicit_.start != "static") return {{"from", "rest"}};
  if (resumed) return {{"from", "static"}, {"resumed", true}};
  const StaticStart st = static_start(c, m);
  s.start_from(st.u, st.forces);
  return {{"from", "static"},
          {"wall_contacts", st.wall_contacts},
          {"solves", st.rounds},
          {"overstressed_bonds", st.overstressed},
          {"force_residual", st.force_residual},
          {"seconds", st.seconds}};
}

} // namespace bdem
