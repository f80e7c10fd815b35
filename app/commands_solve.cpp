// The commands that solve one case: static, explicit, crosscheck, analyze.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "app/Progress.hpp"
#include "app/command_support.hpp"
#include "app/commands.hpp"
#include "drivers/run_analyze.hpp"
#include "drivers/run_case.hpp"
#include <filesystem>

#include "drivers/run_cutting.hpp"
#include "drivers/run_explicit.hpp"
#include "drivers/run_punch.hpp"
#include "drivers/run_strength.hpp"
#include "solvers/PetscSolver.hpp"

namespace bdem::app {
namespace {

ExplicitRunOptions explicit_options(const ExplicitArgs& a, const std::string& out,
                                    Progress& progress) {
  ExplicitRunOptions o;
  o.out_dir = out;
  o.every = a.every;
  o.history_every = std::max(1L, a.history_every);
  o.checkpoint_every = a.checkpoint_every;
  o.frame_times = a.frame_times;
  std::sort(o.frame_times.begin(), o.frame_times.end());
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

void print_strength(const nlohmann::json& j) {
  const auto& st = j["strength"];
  const bool brazilian = j["test"] == "brazilian";
  std::printf("case %s (%s): %zu particles, %zu bonds (CN %.4f)\n",
              j["case"].get<std::string>().c_str(), j["test"].get<std::string>().c_str(),
              j["particles"].get<std::size_t>(), j["bonds"].get<std::size_t>(),
              j["CN"].get<double>());
  std::printf("  %ld steps of dt %.4g s, stopped by %s at strain %.4g\n", j["steps"].get<long>(),
              j["dt"].get<double>(), j["stopped_by"].get<std::string>().c_str(),
              st["velocity"].get<double>() * j["time"].get<double>() /
                  (brazilian ? st["diameter"] : st["height"]).get<double>());
  std::printf("  %s %.6e Pa (%s) at strain %.4g\n",
              brazilian ? "tensile strength" : "peak strength (UCS)",
              st["peak_stress"].get<double>(), st["formula"].get<std::string>().c_str(),
              st["strain_at_peak"].get<double>());
  if (!brazilian) std::printf("  E50 %.6e Pa\n", st["E50"].get<double>());
  std::printf("  broken bonds %zu (%zu at the peak; tension %zu, shear %zu), fragments %zu\n",
              j["broken_bonds"].get<std::size_t>(), st["broken_at_peak"].get<std::size_t>(),
              st["broken_tension"].get<std::size_t>(), st["broken_shear"].get<std::size_t>(),
              j["fragments"]["count"].get<std::size_t>());
}

} // namespace

int run_strength(const StrengthArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    const std::string out = a.out_dir.empty() ? "out/" + c.name + "_strength" : a.out_dir;
    Progress progress(a.quiet);
    const nlohmann::json j = run_strength_pair(c, explicit_options(a, out, progress));
    progress.done();
    print_strength(j["ucs_failure"]);
    print_strength(j["brazilian"]);
    if (j.contains("incomplete")) {
      // A peak that is no failure is no strength: no ratio.
      std::fprintf(stderr, "bdem: strength %s: no strength ratio: %s\n", a.case_file.c_str(),
                   j["incomplete"].get<std::string>().c_str());
      std::printf("  written: %s/partial/ (summary.json, ucs_failure/, brazilian/)\n", out.c_str());
      for (const char* test : {"ucs_failure", "brazilian"})
        if (j[test]["stopped_by"] == "max_steps") return 4;
      return 1;
    }
    std::printf("compressive / tensile strength = %.6e / %.6e = %.4f\n",
                j["compressive_strength"].get<double>(), j["tensile_strength"].get<double>(),
                j["ratio"].get<double>());
    std::printf("  written: %s/summary.json, ucs_failure/, brazilian/, strength.png\n",
                out.c_str());
    if (a.plot) plot(a.plot_script, out, "the summary");
    return 0;
  });
}

namespace {

// How a run with explicit.start = "static" began.
void print_start(const nlohmann::json& j) {
  if (!j.contains("start") || j["start"]["from"] != "static" || j["start"].contains("resumed"))
    return;
  const auto& s = j["start"];
  std::printf("  started from the static equilibrium: %zu disks pressing the walls, %d solves\n",
              s["wall_contacts"].get<std::size_t>(), s["solves"].get<int>());
  if (s["overstressed_bonds"].get<std::size_t>() > 0)
    std::printf("  WARNING: %zu bonds are loaded past their strength in that equilibrium and break "
                "at the first step\n",
                s["overstressed_bonds"].get<std::size_t>());
}

// Where an explicit run's files went, and its exit status: 4, its files in DIR/partial, when
// explicit.max_steps stopped it before the end its test runs to.
int explicit_end(const nlohmann::json& j, const std::string& out) {
  if (j.value("stopped_by", "") != "max_steps") {
    std::printf("  written: %s/summary.json, history.csv, result.h5, result.xdmf\n", out.c_str());
    return 0;
  }
  const std::string why = j.value("incomplete", "stopped by explicit.max_steps");
  std::printf("  STOPPED BY explicit.max_steps: %s\n", why.c_str());
  std::fprintf(stderr, "bdem: %s: %s\n", j.value("case", "").c_str(), why.c_str());
  if (!out.empty())
    std::printf("  written beside the earlier results: %s/partial/ (summary.json, history.csv, "
                "result.h5, result.xdmf)\n",
                out.c_str());
  return 4;
}

// The explicit run a case's test asks for (UCS to rest, cutting, strength test), printed.
int explicit_of_test(const CaseConfig& c, const ExplicitRunOptions& o, Progress& progress,
                     const std::string& resumed) {
  const std::string& out = o.out_dir;
  if (c.test.type == "cutting") {
    const CuttingRun r = run_cutting_case(c, o);
    progress.done();
    const auto& j = r.summary;
    std::printf("case %s (cutting)%s: %zu particles, %zu bonds (CN %.4f)\n", c.name.c_str(),
                resumed.c_str(), r.model.particles.size(), r.model.bonds.size(),
                j["CN"].get<double>());
    print_start(j);
    std::printf("  %ld steps of dt %.4g s; cutter travelled %.4g m\n", r.steps, r.dt,
                c.test.cutter_speed * j["time"].get<double>());
    std::printf("  cutting force x: peak %.6e N/m, mean %.6e N/m\n",
                j["cutting"]["peak_force_x"].get<double>(),
                j["cutting"]["mean_force_x"].get<double>());
    if (j.contains("fragments"))
      std::printf("  broken bonds %zu, fragments %zu, fracture length %.6g m\n",
                  j["broken_bonds"].get<std::size_t>(), j["fragments"]["count"].get<std::size_t>(),
                  j["fracture_length"].get<double>());
    else
      std::printf("  bonds unbreakable (no bonds.tensile_strength or bonds.cohesion)\n");
    return explicit_end(j, out);
  }
  if (c.test.type == "ucs_failure" || c.test.type == "brazilian") {
    const StrengthRun r = run_strength_case(c, o);
    progress.done();
    if (!resumed.empty()) std::printf("case %s%s\n", c.name.c_str(), resumed.c_str());
    print_strength(r.summary);
    print_start(r.summary);
    return explicit_end(r.summary, out);
  }
  const ExplicitRun r = run_explicit_case(c, o);
  progress.done();
  std::printf("case %s%s: %zu particles, %zu bonds (CN %.4f)\n", c.name.c_str(), resumed.c_str(),
              r.model.particles.size(), r.model.bonds.size(), r.summary["CN"].get<double>());
  print_explicit(r);
  return explicit_end(r.summary, out);
}

} // namespace

int run_explicit(const ExplicitArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    const std::string out = a.out_dir.empty() ? "out/" + c.name : a.out_dir;
    Progress progress(a.quiet);
    return explicit_of_test(c, explicit_options(a, out, progress), progress, "");
  });
}

int run_resume(const ExplicitArgs& a) {
  const std::string where = (std::filesystem::path(a.out_dir) / "checkpoint.h5").string();
  return guarded(where, [&] {
    try {
      const Checkpoint cp = read_checkpoint(where);
      CaseConfig c = parse_case(cp.case_toml, where);
      if (!cp.case_name.empty()) c.name = cp.case_name;
      if (!cp.case_file.empty()) c.file = cp.case_file;
      ExplicitArgs args = a;
      // Frames, history rows and checkpoints as the interrupted run had them, unless given (-1:
      // not given; the options' checks refuse it as a value).
      const auto as_run = [&](long given, const std::string& key, long least) {
        return given >= 0 ? given
                          : static_cast<long>(
                                cp.state.count_in(key, least, std::numeric_limits<long>::max()));
      };
      args.every = as_run(a.every, "driver/every", 0);
      args.history_every = as_run(a.history_every, "driver/history_every", 1);
      args.checkpoint_every = as_run(a.checkpoint_every, "driver/checkpoint_every", 1);
      Progress progress(a.quiet);
      ExplicitRunOptions o = explicit_options(args, a.out_dir, progress);
      o.resume = &cp;
      return explicit_of_test(c, o, progress,
                              " resumed at step " + std::to_string(static_cast<long long>(
                                                        cp.state.count("run/steps"))));
    } catch (const CheckpointError& e) {
      // A damaged, edited or inconsistent checkpoint is bad input, as a bad case file is.
      std::cerr << "bdem: cannot resume from " << where << ": " << e.what() << "\n";
      return 2;
    }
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
    std::printf("  written: %s/%ssummary.json\n", out.c_str(), x.agrees ? "" : "partial/");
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
    // Options CHOLMOD would never read are refused, not ignored.
    if (!a.petsc_options.empty() && c.solver.type != "petsc")
      throw CaseError("--petsc is for solver.type = \"petsc\", and " + c.file +
                      " solves with solver.type = \"" + c.solver.type +
                      "\" (add --set solver.type=petsc)");
    if (!a.petsc_options.empty()) petsc_insert_options(a.petsc_options);
    const std::string out = a.out_dir.empty() ? "out/" + c.name : a.out_dir;
    // Several MPI ranks: only the PETSc backend runs distributed (every rank builds the whole
    // model and assembles its own rows; rank 0 writes and prints, see mpi_gate).
    require_distributed_solver(c);
    if (c.test.type == "punch") {
      const PunchRun run = run_punch_case(c, out);
      const auto& j = run.summary;
      std::printf("case %s: punch test, %zu particles, %zu bonds (CN %.4f), %ld unknowns\n",
                  c.name.c_str(), j["particles"].get<std::size_t>(), j["bonds"].get<std::size_t>(),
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
    const auto& j = run.summary;
    std::printf("case %s: %zu particles, %zu bonds (CN %.4f), %ld unknowns\n", c.name.c_str(),
                j["particles"].get<std::size_t>(), j["bonds"].get<std::size_t>(),
                j["CN"].get<double>(), run.result.unknowns);
    std::printf("  nu (Eq. 29)         %.6f\n", run.measures.nu);
    std::printf("  E (Eq. 30)          %.6e Pa\n", run.measures.E);
    std::printf("  E_internal (C-D)    %.6e Pa\n", run.measures.E_internal);
    std::printf("  nu_fit, E_fit       %.6f   %.6e Pa (strain fit, %d central disks)\n",
                run.measures.nu_fit, run.measures.E_fit, run.measures.fit_particles);
    std::printf("  plane strain nu'    %.6f   E' %.6e Pa (Eq. 31-32)\n",
                run.measures.nu_plane_strain, run.measures.E_plane_strain);
    std::printf("  top-wall force      %.6e N/m\n", run.measures.force);
    if (c.loads.gravity > 0)
      std::printf("  (loads.gravity = %g m/s^2: these readings include the disks' weight; Eq. "
                  "29-30 assume the wall's load alone)\n",
                  c.loads.gravity);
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

} // namespace bdem::app
