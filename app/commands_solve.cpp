// The commands that solve one case: static, explicit, crosscheck, analyze.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "app/Progress.hpp"
#include "app/command_support.hpp"
#include "app/commands.hpp"
#include "drivers/build_model.hpp"
#include "drivers/loading/LoadingTest.hpp"
#include "drivers/loading/report.hpp"
#include "drivers/run_analyze.hpp"
#include "drivers/run_explicit.hpp"
#include "drivers/run_strength.hpp"
#include "drivers/run_ucs3d_explicit.hpp"
#include "solvers/PetscSolver.hpp"

namespace bdem::app {
namespace {

ExplicitRunOptions explicit_options(const ExplicitArgs& a, const std::string& out,
                                    Progress& progress) {
  ExplicitRunOptions o = ExplicitRunOptions::controls(out, a.every, a.history_every,
                                                      a.checkpoint_every, a.frame_times);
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

} // namespace

int run_strength(const StrengthArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    const std::string out = a.out_dir.empty() ? "out/" + c.name + "_strength" : a.out_dir;
    Progress progress(a.quiet);
    const nlohmann::json j = run_strength_pair(c, explicit_options(a, out, progress));
    progress.done();
    std::fputs(strength_report(j["ucs_failure"]).c_str(), stdout);
    std::fputs(strength_report(j["brazilian"]).c_str(), stdout);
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

// The explicit run of the case's test, reported.
int explicit_of_test(const CaseConfig& c, const ExplicitRunOptions& o, Progress& progress,
                     const std::string& resumed) {
  const LoadingTest& test = test_for(c, Command::explicit_run);
  const nlohmann::json j = test.run_explicit(c, o);
  progress.done();
  std::fputs(test.explicit_report(c, j, resumed).c_str(), stdout);
  return explicit_end(j, o.out_dir);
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

namespace {
// What `bdem crosscheck` prints of its summary (the model's size given: under mpirun the 2D
// static run's model is the rank's part) and its exit status.
int crosscheck_report(const CaseConfig& c, std::size_t particles, std::size_t bonds,
                      const nlohmann::json& summary, bool agrees, const std::string& out) {
  const auto& j = summary["crosscheck"];
  const bool converged = j["converged"].get<bool>();
  std::printf("case %s: %zu particles, %zu bonds (CN %.4f)\n", c.name.c_str(), particles, bonds,
              summary["CN"].get<double>());
  std::printf("                 static          explicit\n");
  std::printf("  nu (Eq. 29)    %-15.6f %-15.6f\n", j["nu_static"].get<double>(),
              j["nu_explicit"].get<double>());
  std::printf("  E (Eq. 30)     %-15.6e %-15.6e\n", j["E_static"].get<double>(),
              j["E_explicit"].get<double>());
  std::printf("  seconds        %-15.4f %-15.4f (explicit / static = %.0f)\n",
              j["seconds_static"].get<double>(), j["seconds_explicit"].get<double>(),
              j["speedup"].get<double>());
  std::printf("  ||u_explicit - u_static|| / ||u_static|| = %.3e, %ld explicit steps%s\n",
              j["u_rel_l2"].get<double>(), j["steps"].get<long>(),
              converged ? "" : " (STOPPED BY explicit.max_steps)");
  std::printf("  %s (tolerances: nu %.3g, E %.3g relative, u %.3g)\n",
              agrees ? "AGREE" : "DISAGREE", j["tolerance"]["nu"].get<double>(),
              j["tolerance"]["E_relative"].get<double>(), j["tolerance"]["u_rel_l2"].get<double>());
  std::printf("  written: %s/%ssummary.json\n", out.c_str(), agrees ? "" : "partial/");
  return agrees ? 0 : 5;
}
} // namespace

int run_crosscheck(const ExplicitArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    const std::string out = a.out_dir.empty() ? "out/" + c.name : a.out_dir;
    Progress progress(a.quiet);
    if (case_dimension(c) == 3) {
      test_for(c, Command::crosscheck);
      const Crosscheck3d x = run_ucs3d_crosscheck(c, explicit_options(a, out, progress));
      progress.done();
      return crosscheck_report(c, x.summary["particles"].get<std::size_t>(),
                               x.summary["bonds"].get<std::size_t>(), x.summary, x.agrees, out);
    }
    const Crosscheck x = run_crosscheck(c, explicit_options(a, out, progress));
    progress.done();
    return crosscheck_report(c, x.static_run.model.particles.size(),
                             x.static_run.model.bonds.size(), x.summary, x.agrees, out);
  });
}

int run_analyze(const StaticArgs& a) {
  return guarded(a.case_file, [&] {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    const std::string out = a.out_dir.empty() ? "out/" + c.name : a.out_dir;
    const auto j = run_analyze_case(c, out);
    if (j.value("dimension", 2) == 3) {
      std::fputs(analyze_3d_report(c, j).c_str(), stdout);
      std::printf("  written: %s/analysis.json\n", out.c_str());
      return 0;
    }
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
    CaseConfig c = load_case(a.case_file, a.overrides);
    // PETSc options ask for PETSc where the case leaves the choice open; options CHOLMOD would
    // never read are refused, not ignored.
    if (!a.petsc_options.empty() && c.solver.type == "auto") c.solver.type = "petsc";
    if (!a.petsc_options.empty() && c.solver.type != "petsc")
      throw CaseError("--petsc is for solver.type = \"petsc\", and " + c.file +
                      " solves with solver.type = \"" + c.solver.type +
                      "\" (add --set solver.type=petsc)");
    if (!a.petsc_options.empty()) petsc_insert_options(a.petsc_options);
    const std::string out = a.out_dir.empty() ? "out/" + c.name : a.out_dir;
    // Several MPI ranks: only the PETSc backend runs distributed (every rank builds the whole
    // model and assembles its own rows; rank 0 writes and prints, see mpi_gate).
    require_distributed_solver(c);
    const LoadingTest& test = test_for(c, Command::static_solve);
    const nlohmann::json j = test.solve_static(c, out, nullptr);
    std::fputs(test.static_report(c, j).c_str(), stdout);
    std::printf("  written: %s/summary.json, result.h5, result.xdmf\n", out.c_str());
    return 0;
  });
}

} // namespace bdem::app
