#include "drivers/run_ucs3d_explicit.hpp"

#include <cmath>
#include <sstream>

#include "drivers/ExplicitOutputs.hpp"
#include "drivers/loading/report.hpp"
#include "drivers/result_checks.hpp"
#include "drivers/run_explicit.hpp"
#include "drivers/run_ucs3d.hpp"
#include "drivers/wall_clock.hpp"
#include "explicit/ExplicitSolver.hpp"

namespace bdem {
namespace {

// Energy is conserved up to what damping takes: the platens' work (and gravity's, and the
// elastic energy the run starts with) is all the particles can get. Their kinetic energy plus
// what damping took exceeds it by the elastic energy's deficit, and in a stable block that
// deficit is bounded by the input (the elastic energy stays >= 0 when the bonds with the pins
// are positive definite); twice the input is out of reach but for a mode of negative energy
// growing without bound, which is what a block below its ks/kn limit does.
void check_stable(const CaseConfig& c, const ExplicitSolver& s) {
  const EnergyBalance e = s.energy();
  const double input = e.initial + std::abs(e.work) + std::abs(e.gravity);
  const double gained = e.kinetic + e.damping;
  if (std::isfinite(gained) && !(gained > 2 * input && gained > 0)) return;
  std::ostringstream m;
  m.precision(4);
  m << "the explicit run is unstable: at step " << s.steps() << " (t = " << s.time()
    << " s) the kinetic energy and the damping's work, " << gained
    << " J, exceed twice the energy the platens have put in, " << input
    << " J, and the elastic energy is " << e.elastic
    << " J: a mode of negative energy grows, which no load drives. The block is not stable at "
       "bonds.ks_ratio = "
    << c.bonds.ks_ratio
    << " (a free DLSM block loses definiteness below about -0.55; bdem static on this case "
       "says where the unstable mode lives and above which ks/kn this block is stable)";
  throw ModelError(m.str());
}

// The explicit DLSM takes the energy reading only (interactions/dlsm_dynamics): refused by key
// before anything runs (the cross-check's static solve included).
void refuse_pair_reading(const CaseConfig& c) {
  if (c.bonds.dlsm_shear != "energy")
    throw CaseError(c.file + ": bonds.dlsm_shear = \"" + c.bonds.dlsm_shear +
                    "\": the explicit DLSM takes the energy-consistent reading only (its pair "
                    "reading's forces conserve no angular momentum and have no energy to check); "
                    "bdem static solves the pair reading");
}

} // namespace

Ucs3dExplicitRun run_ucs3d_explicit(const CaseConfig& c, const ExplicitRunOptions& o) {
  const auto t_start = Clock::now();
  refuse_pair_reading(c);
  if (c.explicit_.start != "rest")
    throw CaseError(c.file + ": explicit.start = \"" + c.explicit_.start +
                    "\" is for tests with segment walls (cutting, ucs_failure, brazilian); the "
                    "UCS's explicit run loads from rest to compare with the static solve");
  const PreparedUcs3d prep = prepare_ucs3d(c);
  const Model& m = prep.model;
  const ExplicitParams p = explicit_params(c, m);
  ExplicitSolver s(m, prep.dofs, p);
  const int top = wall_index(m.walls, "top");
  const double U = c.test.displacement, v = c.test.velocity, tol = c.explicit_.tolerance;
  check_wall_step(v, s.dt(), smallest_radius(m.particles), c.file, "test.velocity");
  const long max_steps = c.explicit_.max_steps;
  auto wall_disp = [&](double t) { return std::min(v * t, U); };
  const auto finite_or_0 = [](double x) { return std::isfinite(x) ? x : 0.0; };
  auto row = [&] {
    const double Ut = wall_disp(s.time());
    std::vector<double> r = {static_cast<double>(s.steps()), s.time()};
    // The readings as they stand, Eq. 30's E against the platen's displacement so far (none
    // before it moves).
    Ucs3dMeasures me;
    if (Ut > 0)
      me = Ucs3dTest(Ut, c.wall_kn(), prep.test.plane_strain())
               .measure(m, s.displacement(), s.wall_reactions());
    r.insert(r.end(), {me.force, Ut, finite_or_0(me.nu), finite_or_0(me.E), finite_or_0(me.nu_fit),
                       finite_or_0(me.E_fit), s.unbalanced_ratio()});
    return r;
  };
  ExplicitOutputs out(c, o, m, s,
                      {"step", "time", "wall_force", "wall_displacement", "nu", "E", "nu_fit",
                       "E_fit", "unbalanced_ratio"},
                      row, [](SavedState&) {});
  Ucs3dExplicitRun run;
  const long report = std::max(1L, std::min(max_steps / 200, 2000L));
  while (s.steps() < max_steps) {
    // The platen is where it must be at the end of this step.
    const double Ut = wall_disp(s.time() + s.dt());
    s.set_wall_displacement(static_cast<std::size_t>(top), 0.0, -Ut);
    s.step();
    check_stable(c, s);
    const bool loading = v * s.time() < U;
    if (out.after_step()) return stopped_run<Ucs3dExplicitRun>(s); // as if killed
    if (o.progress && s.steps() % report == 0)
      out.report(o.progress, {s.steps(), max_steps, s.time(), Ut, s.unbalanced_ratio(),
                              s.kinetic_energy(), loading, U, tol});
    if (!loading && s.unbalanced_ratio() < tol && s.kinetic_energy() < tol * s.elastic_energy()) {
      run.converged = true;
      break;
    }
  }
  run.u = s.displacement();
  run.measures = prep.test.measure(m, run.u, s.wall_reactions());
  run.steps = s.steps();
  nlohmann::json j = describe_ucs3d(c, prep, run.measures);
  j["dofs"] = prep.dofs.size();
  add_rest_run_summary(m, s, p, run.converged, tol, max_steps, v, j);
  run.seconds = since(t_start);
  j["seconds"] = {{"total", run.seconds}};
  check_explicit_state(s);
  // Readings at rest are the answer; a run stopped on the way (exit 4) may not have them yet.
  if (run.converged) {
    check_ucs3d_reading(c, run.measures);
    require_finite(j);
  }
  out.finish(c.name, "static equilibrium (explicit.tolerance)", j);
  run.summary = std::move(j);
  return run;
}

std::string ucs3d_explicit_report(const CaseConfig& c, const nlohmann::json& j,
                                  const std::string& resumed) {
  std::string t =
      printf_string("case %s%s: 3D, %zu particles, %zu bonds (CN %.4f), plane %s\n", c.name.c_str(),
                    resumed.c_str(), j["particles"].get<std::size_t>(),
                    j["bonds"].get<std::size_t>(), j["CN"].get<double>(), c.test.plane.c_str());
  t += printf_string("  explicit: %ld steps of dt %.4g s (stability limit %.4g s), %s\n",
                     j["steps"].get<long>(), j["dt"].get<double>(), j["critical_dt"].get<double>(),
                     j["converged"].get<bool>()
                         ? "static tolerance reached"
                         : "STOPPED BY explicit.max_steps before reaching the tolerance");
  t += ucs3d_readings_report(c, j);
  t += printf_string("  seconds %.3f\n", j["seconds"]["total"].get<double>());
  return t;
}

Crosscheck3d run_ucs3d_crosscheck(const CaseConfig& c, const ExplicitRunOptions& o,
                                  const CrosscheckTolerance& tol) {
  refuse_pair_reading(c);
  ExplicitRunOptions eo = o;
  eo.out_dir.clear(); // the cross-check writes its own summary
  const Ucs3dStaticRun st = run_ucs3d_static_solve(c, "");
  const Ucs3dExplicitRun ex = run_ucs3d_explicit(c, eo);
  const double u_rel_l2 = translation_rel_l2(st.u, ex.u, DofLayout::point3d());
  const Ucs3dMeasures &ms = st.measures, &me = ex.measures;
  Crosscheck3d x;
  x.agrees = ex.converged && std::abs(me.nu - ms.nu) <= tol.nu &&
             std::abs(me.E / ms.E - 1) <= tol.E_relative && u_rel_l2 <= tol.u_rel_l2;
  nlohmann::json j = st.summary;
  const double ts = j["seconds"]["total"].get<double>(), te = ex.seconds;
  j["crosscheck"] = {
      {"nu_static", ms.nu},
      {"nu_explicit", me.nu},
      {"E_static", ms.E},
      {"E_explicit", me.E},
      {"nu_fit_static", ms.nu_fit},
      {"nu_fit_explicit", me.nu_fit},
      {"E_fit_static", ms.E_fit},
      {"E_fit_explicit", me.E_fit},
      {"u_rel_l2", u_rel_l2},
      {"steps", ex.steps},
      {"converged", ex.converged},
      {"dt", ex.summary["dt"]},
      {"seconds_static", ts},
      {"seconds_explicit", te},
      {"speedup", ts > 0 ? te / ts : 0.0},
      {"bond_updates_per_second",
       te > 0 ? static_cast<double>(ex.steps) * j["bonds"].get<double>() / te : 0.0},
      {"tolerance", {{"nu", tol.nu}, {"E_relative", tol.E_relative}, {"u_rel_l2", tol.u_rel_l2}}},
      {"agrees", x.agrees}};
  require_finite(j["crosscheck"]);
  write_crosscheck(o.out_dir, x.agrees, ex.converged, j);
  x.summary = std::move(j);
  return x;
}

} // namespace bdem
