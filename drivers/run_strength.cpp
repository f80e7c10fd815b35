#include "drivers/run_strength.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "drivers/ExplicitOutputs.hpp"
#include "drivers/StrengthTest.hpp"
#include "drivers/build_model.hpp"
#include "drivers/result_checks.hpp"
#include "drivers/run_quasi_static.hpp"
#include "drivers/static_start.hpp"
#include "explicit/ExplicitSolver.hpp"
#include "io/FrameWriter.hpp"
#include "io/History.hpp"
#include "io/OutputSet.hpp"
#include "io/Summary.hpp"

namespace bdem {

Model build_strength_specimen(const CaseConfig& c, double& t_packing, double& t_bonds) {
  auto t = Clock::now();
  Model m;
  m.particles = build_packing(c.packing, c.rows());
  if (c.test.type == "brazilian") {
    if (!c.bonds.pairs.empty())
      throw CaseError(c.file + ": bonds.pairs names particles of the packing file, and the "
                               "Brazilian test cuts its disk out of the packing first (the ids "
                               "are no longer the file's): the Brazilian test takes bonds by "
                               "Eq. 12 (bonds.gap or bonds.target_cn)");
    double diameter = 0;
    m.particles = cut_disk_specimen(m.particles, diameter);
    if (m.particles.size() < 3)
      throw CaseError(c.file + ": the Brazilian disk cut from this packing holds " +
                      std::to_string(m.particles.size()) + " disks");
  }
  t_packing = since(t);
  t = Clock::now();
  form_bonds(c, m);
  t_bonds = since(t);
  set_bond_law(c.bonds, m);
  m.gravity = c.loads.gravity;
  return m;
}

namespace {

struct BreakCounts {
  std::size_t tension = 0, shear = 0;
};
BreakCounts count_breaks(const std::vector<BondBreak>& b) {
  BreakCounts n;
  for (BondBreak k : b) {
    n.tension += k == BondBreak::tension;
    n.shear += k == BondBreak::shear;
  }
  return n;
}

} // namespace

StrengthRun run_strength_case(const CaseConfig& c, const ExplicitRunOptions& o) {
  const auto t_start = Clock::now();
  if (c.test.type != "ucs_failure" && c.test.type != "brazilian")
    throw CaseError(c.file + ": test.type = \"" + c.test.type + "\" is not a strength test");
  if (!bond_law_params(c.bonds).breakable())
    throw CaseError(c.file + ": test.type = \"" + c.test.type +
                    "\" needs bonds that can break (bonds.tensile_strength or bonds.cohesion): "
                    "unbreakable bonds have no peak");
  double t_packing = 0, t_bonds = 0;
  Model m = build_strength_specimen(c, t_packing, t_bonds);
  const StrengthGeometry g = strength_geometry(c, m.particles);
  m.segments = strength_platens(c, g);
  const std::size_t bottom = 0, top = 1;
  ExplicitSolver s(m, DofMap(m.particles.size(), true), explicit_params(c, m));
  const double max_travel = c.test.max_strain * g.length;
  check_wall_step(g.speed, s.dt(), smallest_radius(m.particles), c.file, "test.velocity");
  const long needed = steps_needed(max_travel / g.speed, s.dt(), c.file,
                                   "test.max_strain, test.velocity and the time step");
  const long steps = std::min(c.explicit_.max_steps, needed);
  // The platens' mean push: what the specimen carries, with the inertia of its wave halved.
  auto platen_forces = [&](double& ft, double& fb) {
    const auto& f = s.segment_walls()->wall_forces();
    ft = f[top].fy, fb = -f[bottom].fy;
  };
  auto row = [&] {
    double ft = 0, fb = 0;
    platen_forces(ft, fb);
    const double travel = g.speed * s.time();
    const BreakCounts b = count_breaks(s.broken());
    return std::vector<double>{static_cast<double>(s.steps()),
                               s.time(),
                               travel,
                               g.strain(travel),
                               g.stress(0.5 * (ft + fb)),
                               ft,
                               fb,
                               static_cast<double>(s.broken_count()),
                               static_cast<double>(b.tension),
                               static_cast<double>(b.shear)};
  };
  // The curve up to the peak (for the secant modulus at half of it), the peak, the first break.
  std::vector<double> curve_strain, curve_stress;
  // peak stress, its strain and force, the first break's stress and strain
  std::vector<double> marks(5, 0.0);
  double &peak = marks[0], &peak_strain = marks[1], &peak_force = marks[2];
  double &first_break_stress = marks[3], &first_break_strain = marks[4];
  std::vector<std::int64_t> counts(2, 0); // the peak's step and the bonds broken by then
  const nlohmann::json start = begin_run(c, m, s, o.resume != nullptr);
  ExplicitOutputs out(c, o, m, s,
                      {"step", "time", "platen_travel", "strain", "stress", "top_force",
                       "bottom_force", "broken_bonds", "broken_tension", "broken_shear"},
                      row, [&](SavedState& st) {
                        st.put("driver/curve_strain", curve_strain);
                        st.put("driver/curve_stress", curve_stress);
                        st.put("driver/marks", marks);
                        st.put("driver/counts", counts);
                      });
  if (const SavedState* r = out.resumed()) {
    curve_strain = r->reals("driver/curve_strain");
    r->take("driver/curve_stress", curve_stress, curve_strain.size());
    r->take("driver/marks", marks, marks.size());
    r->take("driver/counts", counts, counts.size());
  }
  std::string stopped_by = s.steps() < needed ? "max_steps" : "max_strain";
  while (s.steps() < steps) {
    s.step();
    double ft = 0, fb = 0;
    platen_forces(ft, fb);
    const double force = 0.5 * (ft + fb), stress = g.stress(force);
    const double strain = g.strain(g.speed * s.time());
    if (stress > peak) {
      peak = stress, peak_strain = strain, peak_force = force;
      counts = {s.steps(), static_cast<std::int64_t>(s.broken_count())};
    }
    if (s.broken_count() > 0 && first_break_strain == 0)
      first_break_stress = stress, first_break_strain = strain;
    if (counts[0] == s.steps()) {
      curve_strain.push_back(strain);
      curve_stress.push_back(stress);
    }
    if (out.after_step()) return stopped_run<StrengthRun>(s); // as if killed
    if (o.progress && s.steps() % std::max(1L, steps / 200) == 0)
      out.report(o.progress, {s.steps(), steps, s.time(), g.speed * s.time(), 0, s.kinetic_energy(),
                              true, max_travel, 0});
    // Past the peak: bonds have broken and the stress has dropped, not a dip of the first touch.
    if (c.test.post_peak > 0 && s.broken_count() > 0 && s.steps() > counts[0] &&
        stress < c.test.post_peak * peak) {
      stopped_by = "post_peak";
      break;
    }
  }
  if (stopped_by != "post_peak") stopped_by = s.steps() < needed ? "max_steps" : "max_strain";
  // E50: the secant to the first point of the rising curve at half the peak.
  double e50 = 0;
  for (std::size_t k = 0; k < curve_stress.size(); ++k)
    if (curve_stress[k] >= 0.5 * peak) {
      const double s0 = k ? curve_stress[k - 1] : 0, e0 = k ? curve_strain[k - 1] : 0;
      const double w = (0.5 * peak - s0) / (curve_stress[k] - s0);
      const double e = e0 + w * (curve_strain[k] - e0);
      e50 = e > 0 ? 0.5 * peak / e : 0;
      break;
    }
  StrengthRun run;
  nlohmann::json j = summary_head(c, m);
  const BreakCounts b = count_breaks(s.broken());
  nlohmann::json st = {{"peak_stress", peak},
                       {"peak_force", peak_force},
                       {"strain_at_peak", peak_strain},
                       {"broken_at_peak", counts[1]},
                       {"first_break_stress", first_break_stress},
                       {"first_break_strain", first_break_strain},
                       {"broken_tension", b.tension},
                       {"broken_shear", b.shear},
                       {"velocity", g.speed},
                       {"strain_rate", g.speed / g.length},
                       {"platen_friction", platen_friction(c)},
                       {"post_peak", c.test.post_peak},
                       {"max_strain", c.test.max_strain}};
  if (g.brazilian) {
    st["diameter"] = g.breadth;
    st["jaw_width"] = 2 * g.platen_half_width;
    st["formula"] = "2 F / (pi D)";
  } else {
    st["width"] = g.breadth;
    st["height"] = g.length;
    st["E50"] = e50;
    st["formula"] = "F / W";
  }
  j["strength"] = st;
  add_run_summary(s, start, j);
  j["stopped_by"] = stopped_by;
  add_breakage_summary(m, s, j);
  run.seconds = since(t_start);
  j["seconds"] = {{"total", run.seconds}, {"packing", t_packing}, {"bonds", t_bonds}};
  check_explicit_state(s);
  require_finite(j);
  out.finish(c.name, "the specimen failed (test.post_peak) or reached test.max_strain", j);
  run.u = s.displacement();
  run.broken = s.broken();
  run.steps = s.steps();
  run.dt = s.dt();
  run.peak_stress = peak;
  run.summary = std::move(j);
  run.model = std::move(m);
  return run;
}

namespace {
/// Empty when the run's specimen failed (its stress fell past the peak, or bonds broke by
/// test.max_strain); otherwise why its peak is no strength.
std::string unfailed_reason(const nlohmann::json& summary, long max_steps) {
  const std::string test = summary.value("test", "");
  const std::string stopped_by = summary.value("stopped_by", "");
  if (stopped_by == "post_peak") return {};
  if (stopped_by == "max_steps")
    return "the " + test + " run stopped by explicit.max_steps = " + std::to_string(max_steps) +
           " at step " + std::to_string(summary.value("steps", 0L)) +
           ", before its specimen failed";
  if (summary.value("broken_bonds", 0L) == 0)
    return "the " + test +
           " run reached test.max_strain with no bond broken: its specimen never "
           "failed";
  return {};
}
} // namespace

nlohmann::json run_strength_pair(const CaseConfig& c, const ExplicitRunOptions& o) {
  refuse_3d(c, "bdem strength");
  const std::filesystem::path dir(o.out_dir);
  // Both tests and the pair's summary are one set: committed together, or beside the earlier
  // results (partial/) when a specimen did not fail.
  std::unique_ptr<OutputSet> set;
  if (!o.out_dir.empty()) set = std::make_unique<OutputSet>(dir);
  nlohmann::json j;
  j["case"] = c.name;
  j["file"] = c.file;
  double strength[2] = {0, 0};
  const char* tests[2] = {"ucs_failure", "brazilian"};
  std::string why;
  for (int k = 0; k < 2; ++k) {
    CaseConfig t = c;
    t.test.type = tests[k];
    ExplicitRunOptions to = o;
    if (!o.out_dir.empty()) to.out_dir = (dir / tests[k]).string();
    to.outputs = set.get();
    to.output_prefix = std::string(tests[k]) + "/";
    if (c.test.method == "quasi_static") {
      const QuasiStaticRun r = run_quasi_static_case(t, to);
      strength[k] = r.peak_stress;
      j[tests[k]] = r.summary;
    } else {
      const StrengthRun r = run_strength_case(t, to);
      strength[k] = r.peak_stress;
      j[tests[k]] = r.summary;
    }
    const std::string reason = unfailed_reason(j[tests[k]], t.explicit_.max_steps);
    if (!reason.empty()) why += (why.empty() ? "" : "; ") + reason;
  }
  if (why.empty()) {
    j["compressive_strength"] = strength[0];
    j["tensile_strength"] = strength[1];
    j["ratio"] = strength[1] > 0 ? strength[0] / strength[1] : 0.0;
  } else {
    // No ratio of strengths that were never reached.
    j["complete"] = false;
    j["incomplete"] = why;
  }
  require_finite(j);
  if (!set) return j;
  set->write_json("summary.json", j);
  if (why.empty())
    set->commit();
  else
    set->commit_partial();
  return j;
}

} // namespace bdem
