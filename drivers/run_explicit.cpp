#include "drivers/run_explicit.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>

#include "drivers/ExplicitOutputs.hpp"
#include "drivers/build_model.hpp"
#include "drivers/loading/LoadingTest.hpp"
#include "drivers/result_checks.hpp"
#include "explicit/ExplicitSolver.hpp"
#include "io/FrameWriter.hpp"
#include "io/History.hpp"
#include "io/OutputSet.hpp"
#include "io/Summary.hpp"
#include "model/Fragments.hpp"

namespace bdem {

ExplicitParams explicit_params(const CaseConfig& c, const Model& m) {
  // Contacts push and rub disks: a law whose particles have no rotations has none.
  if (c.contacts_on() && !m.layout.same_as(DofLayout::disk2d()))
    throw CaseError(c.file + ": contacts act on disks (ux, uy, theta); bonds.law = \"" +
                    m.law.name +
                    "\" has particles without rotations: leave contacts.enabled "
                    "out");
  check_explicit_scales(c, m);
  ExplicitParams p;
  p.damping = c.explicit_.damping;
  p.safety = c.explicit_.safety;
  p.dt = c.explicit_.dt;
  if (c.contacts_on()) {
    const double kn = c.contacts.kn.value_or(c.bonds.kn);
    p.contacts =
        ContactParams{kn, kn * c.contacts.ks_ratio.value_or(c.bonds.ks_ratio), c.contacts.friction};
    p.skin = c.contacts.skin.value_or(0.0);
  }
  return p;
}

void add_run_summary(const ExplicitSolver& s, const nlohmann::json& start, nlohmann::json& j) {
  j["solver"] = "explicit";
  j["start"] = start;
  j["steps"] = s.steps();
  j["time"] = s.time();
  j["dt"] = s.dt();
  j["critical_dt"] = s.critical_dt();
}

nlohmann::json summary_head(const CaseConfig& c, const Model& m) {
  return {{"case", c.name},
          {"file", c.file},
          {"test", c.test.type},
          {"particles", m.particles.size()},
          {"bonds", m.bonds.size()},
          {"CN", contact_number(m.particles.size(), m.bonds.size())},
          {"parameters", run_parameters(c, m)}};
}

FragmentStats add_breakage_summary(const Model& m, const ExplicitSolver& s, nlohmann::json& j) {
  j["broken_bonds"] = s.broken_count();
  const EnergyBalance e = s.energy();
  j["energy"] = {{"kinetic", e.kinetic},   {"elastic", e.elastic},
                 {"wall_work", e.work},    {"gravity_work", e.gravity},
                 {"damping", e.damping},   {"friction", e.friction},
                 {"breakage", e.breakage}, {"unaccounted", e.unaccounted()}};
  if (const Contacts* k = s.contacts())
    j["contacts"] = {{"touching", k->touching()},
                     {"rebuilds", k->rebuilds()},
                     {"friction_work", k->dissipated()}};
  if (!m.law.breakable()) return {};
  // What breakage left: fragments (largest first; a chip is any but the largest) and the
  // fracture length.
  const FragmentStats f =
      find_fragments(m.particles, m.bonds, s.broken(), s.displacement(), m.layout);
  add_fragment_summary(f, j);
  return f;
}

void add_fragment_summary(const FragmentStats& f, nlohmann::json& j) {
  nlohmann::json sizes = nlohmann::json::array();
  for (std::size_t k = 0; k < std::min<std::size_t>(20, f.fragments.size()); ++k)
    sizes.push_back(f.fragments[k].disks);
  const auto describe = [](const Fragment& g) {
    return nlohmann::json{{"disks", g.disks}, {"area", g.area}, {"aspect_ratio", g.aspect_ratio}};
  };
  j["fragments"] = {
      {"count", f.fragments.size()}, {"largest", describe(f.fragments.front())}, {"sizes", sizes}};
  if (f.fragments.size() > 1) j["fragments"]["largest_chip"] = describe(f.fragments[1]);
  j["fracture_length"] = f.fracture_length;
}

void finish_explicit_files(FrameWriter& frames, HistoryCsv& history, const std::string& name,
                           double dt, OutputSet& set, const std::string& prefix,
                           nlohmann::json& j) {
  std::map<std::string, double> num;
  std::map<std::string, std::string> text;
  for (const auto& [k, val] : j["parameters"].items()) {
    if (val.is_number())
      num[k] = val.get<double>();
    else
      text[k] = val.get<std::string>();
  }
  text["case"] = name;
  num["dt"] = dt;
  frames.finish(num, text);
  history.finish();
  j["outputs"].update(
      {{"result", "result.h5"}, {"xdmf", "result.xdmf"}, {"history", "history.csv"}});
  set.write_json(prefix + "summary.json", j);
}

ExplicitRun run_explicit_case(const CaseConfig& c, const ExplicitRunOptions& o) {
  const auto t_start = Clock::now();
  if (c.explicit_.start != "rest")
    throw CaseError(c.file + ": explicit.start = \"" + c.explicit_.start +
                    "\" is for tests with segment walls (cutting, ucs_failure, brazilian); the "
                    "UCS's explicit run loads from rest to compare with the static solve");
  PreparedUcs prep = prepare_ucs(c);
  const Model& m = prep.model;
  const ExplicitParams p = explicit_params(c, m);
  ExplicitSolver s(m, prep.dofs, p);
  const int top = prep.ucs.top_wall(m);
  const double U = c.test.displacement, v = c.test.velocity, tol = c.explicit_.tolerance;
  check_wall_step(v, s.dt(), smallest_radius(m.particles), c.file, "test.velocity");
  const long max_steps = c.explicit_.max_steps;
  auto wall_disp = [&](double t) { return std::min(v * t, U); };
  auto row = [&] {
    const auto u = s.displacement();
    const double Ut = wall_disp(s.time());
    const UcsMeasures me = prep.ucs.measure_at(m, u, s.wall_reactions(), Ut);
    return std::vector<double>{static_cast<double>(s.steps()),
                               s.time(),
                               me.force,
                               Ut,
                               std::isfinite(me.nu) ? me.nu : 0.0,
                               me.E,
                               s.unbalanced_ratio(),
                               static_cast<double>(s.broken_count())};
  };
  ExplicitOutputs out(c, o, m, s,
                      {"step", "time", "wall_force", "wall_displacement", "nu", "E",
                       "unbalanced_ratio", "broken_bonds"},
                      row, [](SavedState&) {});
  ExplicitRun run;
  const long report = std::max(1L, std::min(max_steps / 200, 2000L));
  while (s.steps() < max_steps) {
    // The wall is where it must be at the end of this step.
    const double Ut = wall_disp(s.time() + s.dt());
    s.set_wall_displacement(top, 0.0, -Ut);
    s.step();
    const bool loading = v * s.time() < U;
    if (out.after_step()) return stopped_run<ExplicitRun>(s); // as if killed
    if (o.progress && s.steps() % report == 0)
      out.report(o.progress, {s.steps(), max_steps, s.time(), Ut, s.unbalanced_ratio(),
                              s.kinetic_energy(), loading, U, tol});
    if (!loading && s.unbalanced_ratio() < tol && s.kinetic_energy() < tol * s.elastic_energy()) {
      run.converged = true;
      break;
    }
  }
  run.u = s.displacement();
  run.measures = prep.ucs.measure(m, run.u, s.wall_reactions());
  run.steps = s.steps();
  run.dt = s.dt();
  run.critical_dt = s.critical_dt();
  nlohmann::json j = describe_run(c, prep, run.measures);
  add_rest_run_summary(m, s, p, run.converged, tol, max_steps, v, j);
  run.seconds = since(t_start);
  j["seconds"] = {{"total", run.seconds}};
  check_explicit_state(s);
  // Readings at rest are the answer; a run stopped on the way (exit 4) may not have them yet.
  if (run.converged) {
    check_compression(run.measures, c.loads.gravity == 0);
    require_finite(j);
  }
  out.finish(c.name, "static equilibrium (explicit.tolerance)", j);
  run.summary = std::move(j);
  run.model = std::move(prep.model);
  return run;
}

void add_rest_run_summary(const Model& m, const ExplicitSolver& s, const ExplicitParams& p,
                          bool converged, double tolerance, long max_steps, double velocity,
                          nlohmann::json& j) {
  j["solver"] = "explicit";
  j["steps"] = s.steps();
  j["time"] = s.time();
  j["dt"] = s.dt();
  j["critical_dt"] = s.critical_dt();
  j["converged"] = converged;
  j["stopped_by"] = converged ? "tolerance" : "max_steps";
  j["unbalanced_ratio"] = s.unbalanced_ratio();
  add_breakage_summary(m, s, j);
  j["explicit"] = {{"damping", p.damping},
                   {"safety", p.safety},
                   {"tolerance", tolerance},
                   {"max_steps", max_steps},
                   {"velocity", velocity}};
}

Crosscheck run_crosscheck(const CaseConfig& c, const ExplicitRunOptions& o,
                          const CrosscheckTolerance& tol) {
  test_for(c, Command::crosscheck);
  Crosscheck x;
  ExplicitRunOptions eo = o;
  eo.out_dir.clear(); // the cross-check writes its own summary
  x.static_run = run_static_case(c, "");
  x.explicit_run = run_explicit_case(c, eo);
  x.u_rel_l2 =
      translation_rel_l2(x.static_run.result.u, x.explicit_run.u, x.static_run.model.layout);
  const auto& ms = x.static_run.measures;
  const auto& me = x.explicit_run.measures;
  x.agrees = x.explicit_run.converged && std::abs(me.nu - ms.nu) <= tol.nu &&
             std::abs(me.E / ms.E - 1) <= tol.E_relative && x.u_rel_l2 <= tol.u_rel_l2;
  nlohmann::json j = x.static_run.summary;
  const double ts = j["seconds"]["total"].get<double>(), te = x.explicit_run.seconds;
  j["crosscheck"] = {
      {"nu_static", ms.nu},
      {"nu_explicit", me.nu},
      {"E_static", ms.E},
      {"E_explicit", me.E},
      {"u_rel_l2", x.u_rel_l2},
      {"steps", x.explicit_run.steps},
      {"converged", x.explicit_run.converged},
      {"seconds_static", ts},
      {"seconds_explicit", te},
      {"speedup", ts > 0 ? te / ts : 0.0},
      {"tolerance", {{"nu", tol.nu}, {"E_relative", tol.E_relative}, {"u_rel_l2", tol.u_rel_l2}}},
      {"agrees", x.agrees}};
  require_finite(j["crosscheck"]);
  write_crosscheck(o.out_dir, x.agrees, x.explicit_run.converged, j);
  x.summary = std::move(j);
  return x;
}

double translation_rel_l2(const std::vector<double>& us, const std::vector<double>& ue,
                          const DofLayout& layout) {
  // Both full vectors of the model's layout: the translations compared (the first dim
  // components: ux, uy of a disk; ux, uy, uz of a point).
  const auto nc = static_cast<std::size_t>(layout.components);
  const auto dim = static_cast<std::size_t>(layout.dim);
  double num = 0, den = 0;
  for (std::size_t k = 0; k < us.size() / nc; ++k)
    for (std::size_t a = 0; a < dim; ++a) {
      const double d = ue[nc * k + a] - us[nc * k + a];
      num += d * d;
      den += us[nc * k + a] * us[nc * k + a];
    }
  return den > 0 ? std::sqrt(num / den) : 0.0;
}

void write_crosscheck(const std::string& out_dir, bool agrees, bool converged, nlohmann::json& j) {
  if (out_dir.empty()) return;
  // A disagreement is no checked answer: its summary goes beside the earlier results.
  if (!agrees) j["complete"] = false;
  if (!agrees)
    j["incomplete"] = converged
                          ? "the static and explicit solves disagree beyond the tolerances"
                          : "the explicit run stopped by explicit.max_steps before the tolerance";
  OutputSet set(out_dir);
  set.write_json("summary.json", j);
  if (agrees)
    set.commit();
  else
    set.commit_partial();
}

} // namespace bdem
