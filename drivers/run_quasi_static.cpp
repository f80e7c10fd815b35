#include "drivers/run_quasi_static.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "drivers/StrengthTest.hpp"
#include "drivers/build_model.hpp"
#include "drivers/result_checks.hpp"
#include "drivers/run_strength.hpp"
#include "drivers/wall_clock.hpp"
#include "io/FrameWriter.hpp"
#include "io/History.hpp"
#include "io/OutputSet.hpp"
#include "model/Fragments.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {
namespace {

void check_quasi_static_case(const CaseConfig& c) {
  const std::string where = c.file + ": test.method = \"quasi_static\"";
  if (c.test.type != "ucs_failure" && c.test.type != "brazilian")
    throw CaseError(where +
                    " is for the strength tests (test.type = \"ucs_failure\" or "
                    "\"brazilian\"), not test.type = \"" +
                    c.test.type + "\"");
  // The default, "auto", means CHOLMOD here: the method is the factor's updates.
  if (c.solver.type != "cholmod" && c.solver.type != "auto")
    throw CaseError(where + " updates a CHOLMOD factor event by event: solver.type = \"" +
                    c.solver.type + "\" is not supported yet (set solver.type = \"cholmod\")");
  if (c.loads.gravity != 0)
    throw CaseError(where + " needs loads.gravity = 0: under gravity the response is not "
                            "proportional to the platens' travel");
  if (!bond_law_params(c.bonds).breakable())
    throw CaseError(where + " needs bonds that can break (bonds.tensile_strength or "
                            "bonds.cohesion): unbreakable bonds have no peak");
}

// The platens as the static UCS's walls: frictionless springs (walls.kn) on the disks whose
// surface lies within 1e-6 of the smallest radius of them at the start (and within the jaws'
// reach), the top one displaced down by 1 m (the unit load).
void set_unit_platens(const CaseConfig& c, const StrengthGeometry& g, Model& m) {
  const double kn = c.wall_kn();
  m.walls = {Wall{"bottom", 0, 1, g.bottom_y, kn, 0, 0}, Wall{"top", 0, -1, -g.top_y, kn, 0, -1}};
  double rmin = INFINITY;
  for (double r : m.particles.radius)
    rmin = std::min(rmin, r);
  m.wall_contacts = find_wall_contacts(m.particles, m.walls, 1e-6 * rmin);
  std::erase_if(m.wall_contacts, [&](const WallContact& w) {
    return std::abs(m.particles.x[w.particle] - g.cx) - g.platen_half_width >=
           m.particles.radius[w.particle];
  });
  for (int w = 0; w < 2; ++w)
    if (std::none_of(m.wall_contacts.begin(), m.wall_contacts.end(),
                     [&](const WallContact& k) { return k.wall == w; }))
      throw CaseError(c.file + ": no disk touches the " + m.walls[w].name + " platen");
}

// The bottom platen's disk nearest the middle (ties to the smaller x) holds ux (the frictionless
// platens leave the x translation free) and what the law leaves floating; in the Brazilian test
// its rotation too, since the two loaded disks may stand on one vertical, about which the round
// specimen would turn freely (the explicit test's platen friction holds it there).
int pin_specimen(const CaseConfig& c, const StrengthGeometry& g, const Model& m, DofMap& dofs) {
  int pin = -1;
  for (const WallContact& w : m.wall_contacts) {
    if (w.wall != 0) continue;
    const double d = std::abs(m.particles.x[w.particle] - g.cx);
    if (pin < 0 || d < std::abs(m.particles.x[pin] - g.cx) ||
        (d == std::abs(m.particles.x[pin] - g.cx) &&
         m.particles.x[w.particle] < m.particles.x[pin]))
      pin = w.particle;
  }
  dofs.pin(pin, 0);
  pin_floating(m, dofs, pin);
  if (c.test.type == "brazilian" && dofs.active(pin, 2)) dofs.pin(pin, 2);
  return pin;
}

std::vector<double> scaled(const std::vector<double>& v, double s) {
  std::vector<double> out(v);
  for (double& x : out)
    x *= s;
  return out;
}

std::vector<BondForce> scaled(const std::vector<BondForce>& v, double s) {
  std::vector<BondForce> out(v);
  for (BondForce& f : out)
    f = {f.normal * s, f.shear * s, f.moment * s};
  return out;
}

} // namespace

void prepare_quasi_static(const CaseConfig& c, QuasiStaticSpecimen& s) {
  check_quasi_static_case(c);
  refuse_3d(c, "test.method = \"quasi_static\"");
  s.model = build_strength_specimen(c, s.packing_seconds, s.bonds_seconds);
  s.geometry = strength_geometry(c, s.model.particles);
  set_unit_platens(c, s.geometry, s.model);
  s.dofs = model_unknowns(s.model);
  s.pin = pin_specimen(c, s.geometry, s.model, s.dofs);
}

QuasiStaticRun run_quasi_static_case(const CaseConfig& c, const ExplicitRunOptions& o,
                                     const SequentiallyLinearOptions& so) {
  const auto t_start = Clock::now();
  QuasiStaticSpecimen spec;
  prepare_quasi_static(c, spec);
  const double t_packing = spec.packing_seconds, t_bonds = spec.bonds_seconds;
  const StrengthGeometry& g = spec.geometry;
  const DofMap& dofs = spec.dofs;
  const int pin = spec.pin;
  QuasiStaticRun run;
  const Model& m = spec.model;
  SequentiallyLinearOptions opts = so;
  opts.ordering = c.solver.ordering;
  opts.refactor_rank = c.test.refactor_rank;
  opts.refactor_always = so.refactor_always || c.test.refactor_rank == 0;
  const auto t_solve = Clock::now();
  SequentiallyLinear sla(m, dofs, {pin}, opts);
  // The platens' mean push under the unit travel, and the stress it stands for.
  auto unit_force = [&] {
    const auto r = sla.unit_reactions();
    return 0.5 * (r[1].normal + r[0].normal);
  };
  double force1 = unit_force();
  run.modulus = g.stress(force1) * g.length; // stress over strain of the intact specimen
  std::unique_ptr<OutputSet> own;
  OutputSet* set = o.outputs;
  if (!set && !o.out_dir.empty()) set = (own = std::make_unique<OutputSet>(o.out_dir)).get();
  const std::string prefix = o.outputs ? o.output_prefix : "";
  std::unique_ptr<HistoryCsv> history;
  std::unique_ptr<FrameWriter> frames;
  if (set) {
    history = std::make_unique<HistoryCsv>(
        *set, prefix + "history.csv",
        std::vector<std::string>{"event", "platen_travel", "strain", "stress", "force",
                                 "stress_after", "broken_bonds", "broken_tension", "broken_shear",
                                 "event_bonds"});
    frames = std::make_unique<FrameWriter>(*set, prefix, m);
  }
  const std::vector<double> still(3 * m.particles.size(), 0.0);
  auto frame = [&](long event, double travel) {
    if (frames)
      frames->write_frame(event, travel, scaled(sla.unit_displacement(), travel), still,
                          scaled(sla.unit_bond_forces(), travel), &sla.broken());
  };
  std::size_t tension = 0, shear = 0;
  double peak_strain = 0, peak_force = 0, first_stress = 0, first_strain = 0;
  std::size_t broken_at_peak = 0;
  std::string stopped_by = "max_events", reason;
  // E50: the damaged network's modulus in the state whose loading line first reaches half the
  // peak (the saw-tooth path rises along the current state's secant between events).
  std::vector<double> state_modulus;
  long written = -1;
  for (long k = 0;; ++k) {
    if (k == c.test.max_events) break;
    const BondEvent e = sla.next_event();
    if (e.bonds.empty()) {
      if (k == 0)
        throw CaseError(c.file + ": no bond of the specimen is loaded towards its strength "
                                 "(test.method = \"quasi_static\"): nothing ever breaks");
      stopped_by = "unloaded", reason = "no intact bond is loaded towards its strength";
      break;
    }
    const double travel = e.lambda, strain = g.strain(travel);
    if (strain > c.test.max_strain) {
      stopped_by = "max_strain";
      break;
    }
    QuasiStaticEvent ev{travel, g.stress(travel * force1), travel * force1, 0, e.bonds};
    const double modulus = g.stress(force1) * g.length;
    reason = sla.apply(e);
    if (!reason.empty()) {
      stopped_by = "mechanism";
      break;
    }
    state_modulus.push_back(modulus);
    if (k == 0) first_stress = ev.stress, first_strain = strain;
    if (ev.stress > run.peak_stress)
      run.peak_stress = ev.stress, peak_strain = strain, peak_force = ev.force,
      broken_at_peak = sla.broken_count();
    for (BondBreak b : e.kinds)
      (b == BondBreak::tension ? tension : shear) += 1;
    force1 = unit_force();
    ev.stress_after = g.stress(travel * force1);
    run.events.push_back(ev);
    if (history)
      history->row({static_cast<double>(k), travel, strain, ev.stress, ev.force, ev.stress_after,
                    static_cast<double>(sla.broken_count()), static_cast<double>(tension),
                    static_cast<double>(shear), static_cast<double>(e.bonds.size())});
    if (k == 0 || (o.every > 0 && k % o.every == 0)) frame(k, travel), written = k;
    if (c.test.post_peak > 0 && ev.stress < c.test.post_peak * run.peak_stress) {
      stopped_by = "post_peak";
      break;
    }
  }
  const double solve_seconds = since(t_solve);
  const long last = static_cast<long>(run.events.size()) - 1;
  if (last >= 0 && written != last) frame(last, run.events.back().travel);
  for (std::size_t k = 0; k < run.events.size(); ++k)
    if (run.events[k].stress >= 0.5 * run.peak_stress) {
      run.E50 = state_modulus[k];
      break;
    }
  run.stopped_by = stopped_by;
  run.broken = sla.broken();
  nlohmann::json j = summary_head(c, m);
  j["method"] = "quasi_static";
  nlohmann::json st = {{"peak_stress", run.peak_stress},
                       {"peak_force", peak_force},
                       {"strain_at_peak", peak_strain},
                       {"broken_at_peak", broken_at_peak},
                       {"first_break_stress", first_stress},
                       {"first_break_strain", first_strain},
                       {"broken_tension", tension},
                       {"broken_shear", shear},
                       {"initial_modulus", run.modulus},
                       {"post_peak", c.test.post_peak},
                       {"max_strain", c.test.max_strain},
                       {"platens", "frictionless springs on the disks touching them at the start"}};
  if (g.brazilian) {
    st["diameter"] = g.breadth;
    st["jaw_width"] = 2 * g.platen_half_width;
    st["formula"] = "2 F / (pi D)";
  } else {
    st["width"] = g.breadth;
    st["height"] = g.length;
    st["E50"] = run.E50;
    st["formula"] = "F / W";
  }
  j["strength"] = st;
  j["events"] = {
      {"count", run.events.size()},
      {"updates", sla.updates()},
      {"refactors", sla.refactors()},
      {"tie_tolerance", opts.tie_tolerance},
      {"refactor_rank", opts.refactor_always ? 0 : opts.refactor_rank},
      {"grounded_disks", std::count(sla.grounded().begin(), sla.grounded().end(), 1)},
      {"released_platen_contacts", std::count(sla.released().begin(), sla.released().end(), 1)},
      {"platen_contacts", m.wall_contacts.size()}};
  j["stopped_by"] = stopped_by;
  if (!reason.empty()) j["stop_reason"] = reason;
  j["broken_bonds"] = sla.broken_count();
  const double travel_end = run.events.empty() ? 0 : run.events.back().travel;
  const FragmentStats f = find_fragments(m.particles, m.bonds, sla.broken(),
                                         scaled(sla.unit_displacement(), travel_end), m.layout);
  add_fragment_summary(f, j);
  j["seconds"] = {{"total", since(t_start)},
                  {"packing", t_packing},
                  {"bonds", t_bonds},
                  {"events", solve_seconds},
                  {"solves", sla.solve_seconds()},
                  {"factor_changes", sla.change_seconds()}};
  require_finite(j);
  if (set) {
    HistoryCsv csv(*set, prefix + "fragments.csv", {"disks", "area", "cx", "cy", "aspect_ratio"});
    for (const Fragment& fr : f.fragments)
      csv.row({static_cast<double>(fr.disks), fr.area, fr.cx, fr.cy, fr.aspect_ratio});
    csv.finish();
    j["outputs"]["fragments"] = "fragments.csv";
    finish_explicit_files(*frames, *history, c.name, 0.0, *set, prefix, j);
    if (own) own->commit();
  }
  run.summary = std::move(j);
  run.model = std::move(spec.model);
  return run;
}

} // namespace bdem
