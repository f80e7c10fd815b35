// The commands that run many solves: sweep, calibrate, compare.
#include <chrono>
#include <cstdio>
#include <string>

#include "app/Progress.hpp"
#include "app/command_support.hpp"
#include "app/commands.hpp"
#include "drivers/calibrate.hpp"
#include "drivers/result_checks.hpp"
#include "drivers/run_compare.hpp"
#include "drivers/run_sweep.hpp"
#include "io/OutputSet.hpp"
#include "io/Summary.hpp"

namespace bdem::app {

int run_compare(const CompareArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    require_distributed_solver(c);
    const std::string out = a.out_dir.empty() ? "out/" + c.name + "_compare" : a.out_dir;
    const Comparison r = run_compare(c, out);
    const auto& j = r.summary;
    std::printf("compare %s: %zu particles (CN %.4f) against %s FEM (%s, h = %.4g m, %ld nodes)\n",
                c.name.c_str(), j["dem"]["particles"].get<std::size_t>(),
                j["dem"]["CN"].get<double>(),
                c.fem.plane == "strain" ? "plane-strain" : "plane-stress", c.fem.element.c_str(),
                j["fem"]["element_size"].get<double>(), j["fem"]["nodes"].get<long>());
    if (j.value("dimension", 2) == 3)
      std::printf("  constants from the block's UCS in plane strain (uz = 0): in-plane nu = %.6f, "
                  "E = %.6e Pa; the FEM's 3D nu = %.6f, E = %.6e Pa (Eq. 31-32)",
                  r.nu, r.E, r.fem_nu, r.fem_E);
    else
      std::printf("  constants from the UCS: nu = %.6f, E = %.6e Pa (Eq. 29-30)", r.nu, r.E);
    if (c.fem.plane == "strain" && j.value("dimension", 2) != 3)
      std::printf("; FEM nu' = %.6f, E' = %.6e Pa (Eq. 31-32)", r.fem_nu, r.fem_E);
    std::printf("\n  punch force: DEM %.6e N/m, FEM %.6e N/m (ratio %.4f)\n", r.dem_punch_force,
                r.fem_punch_force, r.dem_punch_force / r.fem_punch_force);
    if (r.rigid_shift_x != 0)
      std::printf("  rigid x-shift removed from the DEM: %.4e m (the two pin different points)\n",
                  r.rigid_shift_x);
    std::printf("  line           points   ||dDEM-FEM||/||FEM||: ux      uy       FEM h vs h/2: ux "
                "   uy\n");
    for (const auto& l : r.lines)
      std::printf("  %-14s %6zu   %22.4f %8.4f %21.4f %7.4f\n", l.name.c_str(), l.samples.size(),
                  l.rel_l2_ux, l.rel_l2_uy, l.refinement_ux, l.refinement_uy);
    std::printf("  written: %s/summary.json, lines/*.csv, result.h5, result.xdmf\n", out.c_str());
    if (a.plot) plot(a.plot_script, out, "the comparison");
    return 0;
  });
}

namespace {
// A 3D DLSM case: the closed form and its check solve (drivers/calibrate_dlsm).
int report_dlsm_calibration(const CalibrateArgs& a, const CaseConfig& c, const CalibrationTarget& t,
                            const CalibrationResult& r, const std::string& out) {
  const auto& k = r.check;
  const double ks = r.calibrated.bonds.ks_ratio * r.calibrated.bonds.kn;
  std::printf("calibrate %s to E = %.6e Pa, nu = %.6f (3D DLSM: the closed form, Eq. 21-23 with "
              "the infinite lattice's alpha = 15/d = %.6g 1/m)\n",
              c.name.c_str(), t.E, t.nu, r.alpha);
  std::printf("  ks/kn = %.6f (Eq. 23 inverted), kn = %.6e N/m (Eq. 21), ks = %.6e N/m\n",
              r.calibrated.bonds.ks_ratio, r.calibrated.bonds.kn, ks);
  std::printf("  check solve (UCS, plane %s, %ld particles), the 3D constants it reads%s:\n",
              k["plane"].get<std::string>().c_str(), k["particles"].get<long>(),
              k["plane"] == "strain" ? " (Eq. 31-32 applied)" : "");
  std::printf("    nu_fit %.6f (target %.6f, %+.4f)   E_fit %.6e Pa (%.4f of the target)\n", r.nu,
              t.nu, r.nu - t.nu, r.E, r.E / t.E);
  std::printf("    nu (Eq. 29) %.6f   E (Eq. 30) %.6e Pa (the platens' springs in series)\n",
              k["nu"].get<double>(), k["E"].get<double>());
  nlohmann::json j = {{"case", c.name},
                      {"file", a.case_file},
                      {"target", {{"E", t.E}, {"nu", t.nu}}},
                      {"method", "closed form (Eq. 21-23, alpha = 15/d), one check solve"},
                      {"alpha", r.alpha},
                      {"reached", true},
                      {"nu", r.nu},
                      {"E", r.E},
                      {"ks_ratio", r.calibrated.bonds.ks_ratio},
                      {"kn", r.calibrated.bonds.kn},
                      {"check", k},
                      {"solves", r.solves},
                      {"seconds", r.seconds}};
  require_finite(j);
  const std::string toml_path = out + "/" + c.name + "_calibrated.toml";
  char head[512];
  std::snprintf(head, sizeof head,
                "Calibrated by `bdem calibrate %s --E %.9g --nu %.9g` (3D DLSM, closed form Eq. "
                "21-23, alpha = 15/d):\nits UCS check reads nu_fit = %.6f, E_fit = %.6e Pa.",
                a.case_file.c_str(), t.E, t.nu, r.nu, r.E);
  j["calibrated_case"] = toml_path;
  OutputSet set(out);
  set.write_text(c.name + "_calibrated.toml", to_toml(r.calibrated, head));
  set.write_json("calibration.json", j);
  set.commit();
  std::printf("  %.3f s; written: %s, %s/calibration.json\n", r.seconds, toml_path.c_str(),
              out.c_str());
  return 0;
}
} // namespace

int run_calibrate(const CalibrateArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    require_distributed_solver(c);
    const std::string out = a.out_dir.empty() ? "out/" + c.name + "_calibrated" : a.out_dir;
    CalibrationTarget t;
    t.E = a.E;
    t.nu = a.nu;
    t.plane_strain = a.plane == "strain";
    t.modulus = a.modulus;
    t.poisson = a.poisson;
    const CalibrationResult r = calibrate(c, t);
    if (r.closed_form) return report_dlsm_calibration(a, c, t, r, out);
    const char* primes = t.plane_strain ? "'" : "";
    std::printf("calibrate %s to E%s = %.6e Pa, nu%s = %.6f (%s; E by %s, nu by %s)\n",
                c.name.c_str(), primes, t.E, primes, t.nu,
                t.plane_strain ? "plane strain, Eq. 31-32" : "plane stress", t.modulus.c_str(),
                t.poisson.c_str());
    std::printf("  affine start: ks/kn = %.6f, kn = %.6e N/m\n", r.affine_ks_ratio, r.affine_kn);
    std::printf("  solve   CN       ks/kn        kn (N/m)       nu          E (Pa)\n");
    int k = 0;
    for (const auto& s : r.log)
      std::printf("  %5d   %-8.4f %-12.6f %-14.6e %-11.6f %.6e\n", ++k, s["CN"].get<double>(),
                  s["ks_ratio"].get<double>(), s["kn"].get<double>(), s["nu"].get<double>(),
                  s["E"].get<double>());
    nlohmann::json j = {{"case", c.name},
                        {"file", a.case_file},
                        {"target", {{"E", t.E}, {"nu", t.nu}, {"plane", a.plane}}},
                        {"reading", {{"modulus", t.modulus}, {"poisson", t.poisson}}},
                        {"reached", r.reached},
                        {"nu", r.nu},
                        {"E", r.E},
                        {"ks_ratio", r.calibrated.bonds.ks_ratio},
                        {"kn", r.calibrated.bonds.kn},
                        {"solves", r.solves},
                        {"seconds", r.seconds},
                        {"geometry_seconds", r.geometry_seconds},
                        {"log", r.log}};
    if (r.calibrated.bonds.target_cn) j["target_cn"] = *r.calibrated.bonds.target_cn;
    require_finite(j);
    if (!r.reached) {
      j["message"] = r.message;
      // No calibration: beside an earlier one, not in its place.
      j["complete"] = false;
      j["incomplete"] = r.message;
      OutputSet set(out);
      set.write_json("calibration.json", j);
      set.commit_partial();
      std::fprintf(stderr, "bdem: calibrate %s: %s\n", a.case_file.c_str(), r.message.c_str());
      std::printf("  %d solves, %.3f s (+ %.3f s building the packing and bonds); written: "
                  "%s/partial/calibration.json\n",
                  r.solves, r.seconds - r.geometry_seconds, r.geometry_seconds, out.c_str());
      return 6;
    }
    const std::string toml_path = out + "/" + c.name + "_calibrated.toml";
    char head[512];
    std::snprintf(head, sizeof head,
                  "Calibrated by `bdem calibrate %s --E %.9g --nu %.9g%s` (E by %s, nu by %s):\n"
                  "UCS gives nu%s = %.6f, E%s = %.6e Pa in %d static solves.",
                  a.case_file.c_str(), t.E, t.nu, t.plane_strain ? " --plane strain" : "",
                  t.modulus.c_str(), t.poisson.c_str(), primes, r.nu, primes, r.E, r.solves);
    j["calibrated_case"] = toml_path;
    OutputSet set(out);
    set.write_text(c.name + "_calibrated.toml", to_toml(r.calibrated, head));
    set.write_json("calibration.json", j);
    set.commit();
    std::printf("  reached: nu%s = %.6f, E%s = %.6e Pa with ks/kn = %.6f, kn = %.6e N/m", primes,
                r.nu, primes, r.E, r.calibrated.bonds.ks_ratio, r.calibrated.bonds.kn);
    if (r.calibrated.bonds.target_cn && r.calibrated.bonds.target_cn != c.bonds.target_cn)
      std::printf(" at CN %.3f (lowered to reach nu)", *r.calibrated.bonds.target_cn);
    std::printf("\n  %d solves, %.3f s (+ %.3f s building the packing and bonds); written: %s, "
                "%s/calibration.json\n",
                r.solves, r.seconds - r.geometry_seconds, r.geometry_seconds, toml_path.c_str(),
                out.c_str());
    return 0;
  });
}

int run_sweep(const SweepArgs& a) {
  return guarded(a.case_file, [&] {
    SweepOptions o;
    o.case_file = a.case_file;
    o.overrides = a.overrides;
    for (const auto& v : a.vary)
      o.axes.push_back(parse_vary(v));
    const CaseConfig c = load_case(a.case_file, a.overrides);
    require_distributed_solver(c);
    const std::string out = a.out_dir.empty() ? "out/" + c.name + "_sweep" : a.out_dir;
    o.out_dir = out;
    Progress progress(a.quiet);
    const auto t0 = std::chrono::steady_clock::now();
    o.progress = [&](std::size_t done, std::size_t total, const std::string& label) {
      const double spent =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double eta = spent / static_cast<double>(done) * static_cast<double>(total - done);
      progress.update(static_cast<long>(done), static_cast<double>(done) / total, eta,
                      std::to_string(done) + "/" + std::to_string(total) + " " + label);
    };
    const SweepResult r = bdem::run_sweep(o);
    progress.done();
    std::printf("sweep of %s: %zu points (%zu failed) in %.2f s; %d packing(s) built, %d bond "
                "network(s) formed, %d symbolic analyses\n",
                c.name.c_str(), r.points.size(), r.failed, r.seconds, r.packings_built,
                r.networks_formed, r.analyses);
    for (const auto& p : r.points)
      if (p["status"] != "ok")
        std::fprintf(stderr, "bdem: point %zu (%s): %s\n", p["point"].get<std::size_t>(),
                     p["vary"].dump().c_str(), p["error"].get<std::string>().c_str());
    std::printf("  written: %s/sweep.csv, sweep.json\n", out.c_str());
    if (a.plot) plot(a.plot_script, out + "/sweep.csv", "the CSV");
    return r.failed ? 3 : 0;
  });
}

} // namespace bdem::app
