#include "drivers/run_cutting.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "drivers/CuttingTest.hpp"
#include "drivers/ExplicitOutputs.hpp"
#include "drivers/build_model.hpp"
#include "drivers/result_checks.hpp"
#include "drivers/static_start.hpp"
#include "explicit/ExplicitSolver.hpp"
#include "io/FrameWriter.hpp"
#include "io/History.hpp"
#include "io/Summary.hpp"
#include "model/Fragments.hpp"

namespace bdem {

CuttingRun run_cutting_case(const CaseConfig& c, const ExplicitRunOptions& o) {
  const auto t_start = Clock::now();
  double t_packing = 0, t_bonds = 0;
  Model m = build_network(c, nullptr, t_packing, t_bonds);
  const CuttingGeometry g = cutting_geometry(c, m.particles);
  m.segments = cutting_walls(c, g);
  const std::size_t face = 3, flank = 4;
  ExplicitSolver s(m, DofMap(m.particles.size(), true), explicit_params(c, m));
  check_wall_step(g.speed, s.dt(), smallest_radius(m.particles), c.file, "test.cutter_speed");
  const long needed = // to the cut length
      steps_needed(g.duration(), s.dt(), c.file,
                   "test.cut_length, test.cutter_speed and the time step");
  const long steps = std::min(c.explicit_.max_steps, needed);
  double peak_fx = 0, sum_fx = 0; // over the steps so far
  auto row = [&] {
    const auto& f = s.segment_walls()->wall_forces();
    // The cutting force: what the disks push back on the cutter, both components.
    return std::vector<double>{static_cast<double>(s.steps()),
                               s.time(),
                               g.speed * s.time(),
                               -(f[face].fx + f[flank].fx),
                               -(f[face].fy + f[flank].fy),
                               static_cast<double>(s.broken_count())};
  };
  const nlohmann::json start = begin_run(c, m, s, o.resume != nullptr);
  ExplicitOutputs out(
      c, o, m, s,
      {"step", "time", "cutter_travel", "cutting_force_x", "cutting_force_y", "broken_bonds"}, row,
      [&](SavedState& st) {
        st.put("driver/peak_force_x", peak_fx);
        st.put("driver/sum_force_x", sum_fx);
      });
  if (const SavedState* r = out.resumed()) {
    peak_fx = r->scalar("driver/peak_force_x");
    sum_fx = r->scalar("driver/sum_force_x");
  }
  while (s.steps() < steps) {
    s.step();
    const auto& f = s.segment_walls()->wall_forces();
    const double fx = -(f[face].fx + f[flank].fx);
    peak_fx = std::max(peak_fx, fx);
    sum_fx += fx;
    if (out.after_step()) return stopped_run<CuttingRun>(s); // as if killed
    if (o.progress && s.steps() % std::max(1L, steps / 200) == 0)
      out.report(o.progress, {s.steps(), steps, s.time(), g.speed * s.time(), 0, s.kinetic_energy(),
                              true, g.speed * g.duration(), 0});
  }
  CuttingRun run;
  nlohmann::json j = summary_head(c, m);
  j["cutting"] = {{"depth", g.depth},
                  {"cutter_angle_deg", c.test.cutter_angle},
                  {"speed", g.speed},
                  {"cut_length", g.length},
                  {"peak_force_x", peak_fx},
                  {"mean_force_x", steps > 0 ? sum_fx / static_cast<double>(s.steps()) : 0.0}};
  add_run_summary(s, start, j);
  j["stopped_by"] = s.steps() < needed ? "max_steps" : "cut_length";
  const FragmentStats f = add_breakage_summary(m, s, j);
  std::unique_ptr<HistoryCsv> profile;
  if (m.law.breakable()) {
    const CutSurface cs = cut_surface(m.particles, s.displacement(), m.layout, f.of_disk, g,
                                      g.tip_x + g.speed * s.time());
    j["cut_surface"] = {{"bins", cs.height.size()},
                        {"bin_width", cs.bin_width},
                        {"from_x", cs.from_x},
                        {"to_x", cs.to_x},
                        {"mean_depth", cs.mean_depth},
                        {"rms_roughness", cs.rms_roughness},
                        {"peak_to_valley", cs.peak_to_valley}};
    if ((profile = out.table("cut_surface.csv", {"x", "height"})))
      for (std::size_t k = 0; k < cs.x.size(); ++k)
        profile->row({cs.x[k], cs.height[k]});
  }
  run.seconds = since(t_start);
  j["seconds"] = {{"total", run.seconds}, {"packing", t_packing}, {"bonds", t_bonds}};
  check_explicit_state(s);
  require_finite(j);
  if (profile) {
    profile->finish(); // staged with the run's other outputs
    j["cut_surface"]["csv"] = "cut_surface.csv";
  }
  out.finish(c.name, "the cutter travelled test.cut_length", j);
  run.u = s.displacement();
  run.steps = s.steps();
  run.dt = s.dt();
  run.summary = std::move(j);
  run.model = std::move(m);
  return run;
}

} // namespace bdem
