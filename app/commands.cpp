#include "app/commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sys/wait.h>

#include "app/Progress.hpp"
#include "cases/calibrate.hpp"
#include "cases/run_analyze.hpp"
#include "cases/run_case.hpp"
#include "cases/run_compare.hpp"
#include "cases/run_explicit.hpp"
#include "cases/run_punch.hpp"
#include "cases/run_sweep.hpp"
#include "explicit/ExplicitSolver.hpp"
#include "io/Summary.hpp"
#include "solvers/PetscSolver.hpp"

namespace bdem::app {

namespace {

// One error policy for every command: bad input 2, unsolvable model 3, anything else 1.
template <class F>
int guarded(const std::string& case_file, F&& body) {
  try {
    return body();
  } catch (const CaseError& e) {
    std::cerr << "bdem: error in case: " << e.what() << "\n";
    return 2;
  } catch (const UnstableTimeStep& e) {
    std::cerr << "bdem: error in case " << case_file << ": " << e.what() << "\n";
    return 2;
  } catch (const ModelError& e) {
    std::cerr << "bdem: cannot solve " << case_file << ": " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "bdem: " << e.what() << "\n";
    return 1;
  }
}

ExplicitRunOptions explicit_options(const ExplicitArgs& a, const std::string& out,
                                    Progress& progress) {
  ExplicitRunOptions o;
  o.out_dir = out;
  o.every = a.every;
  o.history_every = std::max(1L, a.history_every);
  // Loading is the first fifth of the bar; relaxing the rest, on a log scale of the unbalanced
  // ratio from where loading ended down to the tolerance, extrapolated for the time left.
  struct Track {
    double log_r0 = 0, log_r = 0;
    long step = 0;
    std::chrono::steady_clock::time_point t;
  };
  auto track = std::make_shared<Track>();
  o.progress = [&progress, track](const ExplicitProgress& p) {
    char text[160];
    std::snprintf(text, sizeof text, "t %.4g s  %s  unbalanced %.2e", p.time,
                  p.loading ? "loading" : "relaxing", p.unbalanced_ratio);
    const auto now = std::chrono::steady_clock::now();
    const double lr = std::log10(std::max(p.unbalanced_ratio, 1e-300)),
                 lt = std::log10(p.tolerance);
    double fraction = 0.2 * p.wall_displacement / p.target_displacement, eta = -1;
    if (!p.loading) {
      if (track->log_r0 == 0) track->log_r0 = std::max(lr, lt + 1);
      fraction = 0.2 + 0.8 * std::clamp((track->log_r0 - lr) / (track->log_r0 - lt), 0.0, 1.0);
      const double dt = std::chrono::duration<double>(now - track->t).count();
      const double slope = track->step > 0 && dt > 0 ? (track->log_r - lr) / dt : 0; // decades/s
      if (slope > 1e-9 && std::isfinite(slope)) eta = std::max(0.0, (lr - lt) / slope);
    }
    track->log_r = lr;
    track->step = p.step;
    track->t = now;
    progress.update(p.step, fraction, eta, text);
  };
  return o;
}

void print_explicit(const ExplicitRun& r) {
  std::printf("  explicit: %ld steps of dt %.4g s (stability limit %.4g s), %s\n", r.steps, r.dt,
              r.critical_dt,
              r.converged ? "static tolerance reached"
                          : "STOPPED BY explicit.max_steps before reaching the tolerance");
  std::printf("  nu (Eq. 29)         %.6f\n", r.measures.nu);
  std::printf("  E (Eq. 30)          %.6e Pa\n", r.measures.E);
  std::printf("  E_internal (C-D)    %.6e Pa\n", r.measures.E_internal);
  std::printf("  nu_fit, E_fit       %.6f   %.6e Pa (strain fit, %d central disks)\n",
              r.measures.nu_fit, r.measures.E_fit, r.measures.fit_particles);
  std::printf("  seconds %.3f\n", r.seconds);
}

} // namespace

int run_explicit(const ExplicitArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    const std::string out = a.out_dir.empty() ? "out/" + c.name : a.out_dir;
    Progress progress(a.quiet);
    const ExplicitRun r = run_explicit_case(c, explicit_options(a, out, progress));
    progress.done();
    std::printf("case %s: %zu particles, %zu bonds (CN %.4f)\n", c.name.c_str(),
                r.model.particles.size(), r.model.bonds.size(), r.summary["CN"].get<double>());
    print_explicit(r);
    std::printf("  written: %s/summary.json, history.csv, result.h5, result.xdmf\n", out.c_str());
    return r.converged ? 0 : 4;
  });
}

int run_crosscheck(const ExplicitArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    const std::string out = a.out_dir.empty() ? "out/" + c.name : a.out_dir;
    Progress progress(a.quiet);
    const Crosscheck x = run_crosscheck(c, explicit_options(a, out, progress));
    progress.done();
    const auto& j = x.summary["crosscheck"];
    std::printf("case %s: %zu particles, %zu bonds (CN %.4f)\n", c.name.c_str(),
                x.static_run.model.particles.size(), x.static_run.model.bonds.size(),
                x.summary["CN"].get<double>());
    std::printf("                 static          explicit\n");
    std::printf("  nu (Eq. 29)    %-15.6f %-15.6f\n", j["nu_static"].get<double>(),
                j["nu_explicit"].get<double>());
    std::printf("  E (Eq. 30)     %-15.6e %-15.6e\n", j["E_static"].get<double>(),
                j["E_explicit"].get<double>());
    std::printf("  seconds        %-15.4f %-15.4f (explicit / static = %.0f)\n",
                j["seconds_static"].get<double>(), j["seconds_explicit"].get<double>(),
                j["speedup"].get<double>());
    std::printf("  ||u_explicit - u_static|| / ||u_static|| = %.3e, %ld explicit steps%s\n",
                x.u_rel_l2, x.explicit_run.steps,
                x.explicit_run.converged ? "" : " (STOPPED BY explicit.max_steps)");
    std::printf("  %s (tolerances: nu %.3g, E %.3g relative, u %.3g)\n",
                x.agrees ? "AGREE" : "DISAGREE", j["tolerance"]["nu"].get<double>(),
                j["tolerance"]["E_relative"].get<double>(),
                j["tolerance"]["u_rel_l2"].get<double>());
    std::printf("  written: %s/summary.json\n", out.c_str());
    return x.agrees ? 0 : 5;
  });
}

int run_analyze(const StaticArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    const std::string out = a.out_dir.empty() ? "out/" + c.name : a.out_dir;
    const auto j = run_analyze_case(c, out);
    const auto& C = j["C"];
    std::printf("case %s: %zu particles, %zu bonds (CN %.4f), alpha = sum l^2 / area = %.6g\n",
                c.name.c_str(), j["particles"].get<std::size_t>(), j["bonds"].get<std::size_t>(),
                j["CN"].get<double>(), j["alpha"].get<double>());
    std::printf("  affine elasticity (Eq. 17 in 2D, Voigt xx yy xy), Pa:\n");
    for (int r = 0; r < 3; ++r)
      std::printf("    %13.6e %13.6e %13.6e\n", C[r][0].get<double>(), C[r][1].get<double>(),
                  C[r][2].get<double>());
    const auto& iso = j["isotropic"];
    const auto& cf = j["closed_form"];
    std::printf("  anisotropy ||C - C_iso|| / ||C|| = %.3e\n", j["anisotropy"].get<double>());
    std::printf("                   isotropic part   closed form (r = ks/kn)\n");
    std::printf("  nu (plane stress) %-16.6f %-16.6f (1 - r)/(3 + r)\n", iso["nu"].get<double>(),
                cf["nu"].get<double>());
    std::printf("  E                 %-16.6e %-16.6e alpha kn (1 + r)/(3 + r)\n",
                iso["E"].get<double>(), cf["E"].get<double>());
    std::printf("  nu' (plane strain) %-15.6f %-16.6f Eq. 31\n",
                iso["nu_plane_strain"].get<double>(), cf["nu_plane_strain"].get<double>());
    std::printf("  3D bonded network (Eq. 23): nu = (1 - r)/(4 + r) = %.6f\n",
                cf["nu_3d_eq23"].get<double>());
    std::printf("  written: %s/analysis.json\n", out.c_str());
    return 0;
  });
}

int run_static(const StaticArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    if (!a.petsc_options.empty()) petsc_insert_options(a.petsc_options);
    const std::string out = a.out_dir.empty() ? "out/" + c.name : a.out_dir;
    // Several MPI ranks: only the PETSc backend runs distributed (every rank builds and
    // assembles the whole model; rank 0 writes and prints).
    if (mpi_world_size() > 1 && c.solver.type != "petsc")
      throw CaseError(c.file + ": solver.type = \"" + c.solver.type + "\" runs on one process; " +
                      "under mpirun use --set solver.type=petsc");
    if (c.test.type == "punch") {
      const PunchRun run = run_punch_case(c, out);
      if (!is_output_rank()) return 0;
      const auto& j = run.summary;
      std::printf("case %s: punch test, %zu particles, %zu bonds (CN %.4f), %ld unknowns\n",
                  c.name.c_str(), run.model.particles.size(), run.model.bonds.size(),
                  j["CN"].get<double>(), run.result.unknowns);
      std::printf("  punch x in [%.4g, %.4g] m on %d disks, pressed %.4g m; supports:", run.xa,
                  run.xb, run.measures.contacts, c.test.displacement);
      for (const auto& w : c.test.supports)
        std::printf(" %s", w.c_str());
      std::printf("\n  punch force         %.6e N/m\n", run.measures.force);
      std::printf("  mean settlement     %.6e m under the punch\n", run.measures.mean_settlement);
      std::printf("  solver %s (%s), residual %.2e, total %.3f s\n",
                  j["solver"].get<std::string>().c_str(), j["ordering"].get<std::string>().c_str(),
                  run.result.residual, j["seconds"]["total"].get<double>());
      std::printf("  written: %s/summary.json, result.h5, result.xdmf\n", out.c_str());
      return 0;
    }
    const StaticRun run = run_static_case(c, out);
    if (!is_output_rank()) return 0; // rank 0 prints for all
    const auto& j = run.summary;
    std::printf("case %s: %zu particles, %zu bonds (CN %.4f), %ld unknowns\n", c.name.c_str(),
                run.model.particles.size(), run.model.bonds.size(), j["CN"].get<double>(),
                run.result.unknowns);
    std::printf("  nu (Eq. 29)         %.6f\n", run.measures.nu);
    std::printf("  E (Eq. 30)          %.6e Pa\n", run.measures.E);
    std::printf("  E_internal (C-D)    %.6e Pa\n", run.measures.E_internal);
    std::printf("  nu_fit, E_fit       %.6f   %.6e Pa (strain fit, %d central disks)\n",
                run.measures.nu_fit, run.measures.E_fit, run.measures.fit_particles);
    std::printf("  plane strain nu'    %.6f   E' %.6e Pa (Eq. 31-32)\n",
                run.measures.nu_plane_strain, run.measures.E_plane_strain);
    std::printf("  top-wall force      %.6e N/m\n", run.measures.force);
    std::printf("  solver %s (%s), residual %.2e\n", j["solver"].get<std::string>().c_str(),
                j["ordering"].get<std::string>().c_str(), run.result.residual);
    if (j.contains("iterations"))
      std::printf("  iterations %d, KSP residual %.2e\n", j["iterations"].get<int>(),
                  j["ksp_residual"].get<double>());
    const auto& s = j["seconds"];
    std::printf("  seconds: assemble %.3f, analyse %.3f, factor %.3f, solve %.3f, total %.3f\n",
                s["assemble"].get<double>(), s["analyse"].get<double>(), s["factor"].get<double>(),
                s["solve"].get<double>(), s["total"].get<double>());
    std::printf("  written: %s/summary.json, result.h5, result.xdmf\n", out.c_str());
    return 0;
  });
}

namespace {
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s)
    q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// Runs a plotting script on a result (a folder or a table); plots are optional, so a failure is
// reported, not fatal. `what` names what is complete without them.
void plot(const std::string& script, const std::string& target, const std::string& what) {
  const std::string cmd = shell_quote(script) + " " + shell_quote(target) + " 2>/dev/null";
  std::fflush(stdout);
  const int status = std::system(cmd.c_str());
  if (status != 0) {
    const bool no_matplotlib = WIFEXITED(status) && WEXITSTATUS(status) == 3;
    std::printf("  plots skipped: %s; %s is complete (plot later with %s %s)\n",
                no_matplotlib ? "python3-matplotlib is not installed" : "plotting failed",
                what.c_str(), script.c_str(), target.c_str());
  }
}
} // namespace

int run_compare(const CompareArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    const std::string out = a.out_dir.empty() ? "out/" + c.name + "_compare" : a.out_dir;
    const Comparison r = run_compare(c, out);
    const auto& j = r.summary;
    std::printf("compare %s: %zu particles (CN %.4f) against %s FEM (%s, h = %.4g m, %ld nodes)\n",
                c.name.c_str(), j["dem"]["particles"].get<std::size_t>(),
                j["dem"]["CN"].get<double>(),
                c.fem.plane == "strain" ? "plane-strain" : "plane-stress", c.fem.element.c_str(),
                j["fem"]["element_size"].get<double>(), j["fem"]["nodes"].get<long>());
    std::printf("  constants from the UCS: nu = %.6f, E = %.6e Pa (Eq. 29-30)", r.nu, r.E);
    if (c.fem.plane == "strain")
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

int run_calibrate(const CalibrateArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    const std::string out = a.out_dir.empty() ? "out/" + c.name + "_calibrated" : a.out_dir;
    CalibrationTarget t;
    t.E = a.E;
    t.nu = a.nu;
    t.plane_strain = a.plane == "strain";
    t.modulus = a.modulus;
    t.poisson = a.poisson;
    const CalibrationResult r = calibrate(c, t);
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
    if (!r.reached) {
      j["message"] = r.message;
      write_json_atomic(out + "/calibration.json", j);
      std::fprintf(stderr, "bdem: calibrate %s: %s\n", a.case_file.c_str(), r.message.c_str());
      std::printf("  %d solves, %.3f s (+ %.3f s building the packing and bonds); written: "
                  "%s/calibration.json\n",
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
    write_text_atomic(toml_path, to_toml(r.calibrated, head));
    j["calibrated_case"] = toml_path;
    write_json_atomic(out + "/calibration.json", j);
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

std::string plot_script_path(const char* argv0, const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) exe = fs::absolute(argv0, ec);
  const fs::path near = exe.parent_path().parent_path().parent_path() / "scripts" / name;
  if (fs::exists(near, ec)) return near.string();
  return std::string(BDEM_SOURCE_DIR) + "/scripts/" + name;
}

int run_sweep(const SweepArgs& a) {
  return guarded(a.case_file, [&] {
    SweepOptions o;
    o.case_file = a.case_file;
    o.overrides = a.overrides;
    for (const auto& v : a.vary)
      o.axes.push_back(parse_vary(v));
    const CaseConfig c = load_case(a.case_file, a.overrides);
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
