// bdem: static elastic analysis of 2D bonded particle models (Zhao et al. 2018).
#include <CLI/CLI.hpp>

#include "app/command_support.hpp"
#include "app/commands.hpp"
#include "app/process.hpp"
#include "io/CaseFile.hpp"
#include "linalg/blas_threads.hpp"
#include "solvers/PetscSolver.hpp"

int main(int argc, char** argv) {
  bdem::use_huge_pages(argv);
  bdem::blas_serial_by_default();
  // PETSc starts only when a case asks for it; then it sees the command line and PETSC_OPTIONS.
  bdem::petsc_remember_args(argc, argv);
  CLI::App app{
      "bdem - implicit static solver for 2D bonded discrete element models\n"
      "(Zhao et al., Int J Numer Anal Methods Geomech 2018).\n"
      "Run `bdem static CASE.toml`, `bdem explicit CASE.toml` or `bdem crosscheck CASE.toml`."};
  app.require_subcommand(1);
  app.footer(bdem::app::styles_help());
  app.set_version_flag("--version", "bdem 0.1.0");

  bdem::app::StaticArgs s;
  auto* st = app.add_subcommand("static", "Solve a case's static elastic state in one linear solve "
                                          "and report nu, E (Eq. 29-32)");
  st->add_option("case", s.case_file, "TOML case file (see cases/ucs_t20.toml)")->required();
  st->add_option("--set", s.overrides,
                 "Override a case key, e.g. --set bonds.ks_ratio=0.2 (repeatable; TOML values, a "
                 "bare word is a string)");
  st->add_option("--out", s.out_dir,
                 "Output folder for summary.json, result.h5, result.xdmf "
                 "(default out/<case name>)");
  st->add_option("--petsc", s.petsc_options,
                 "PETSc options for solver.type = \"petsc\", e.g. --petsc \"-ksp_rtol 1e-12 "
                 "-ksp_monitor\" (PETSC_OPTIONS works too); default CG + multigrid (bdem's finest "
                 "level over GAMG), rtol 1e-10 on the true residual; an option PETSc never "
                 "uses (misspelt) is an error");
  st->footer("Case file keys:\n" + bdem::case_keys_help() +
             "\nExit status: 0 solved; 2 bad case file or option (an unused PETSc option, "
             "--petsc with CHOLMOD); 3 model cannot be solved (mechanism, or a PETSc solve "
             "short of its tolerance); 1 other failure.");

  bdem::app::ExplicitArgs e;
  auto* ex = app.add_subcommand(
      "explicit",
      "Run the same case with the explicit damped dynamic solver: load quasi-statically, "
      "then relax to static equilibrium");
  auto* cc = app.add_subcommand(
      "crosscheck", "Solve the case both ways (static and explicit) and compare nu, E and the "
                    "displacement field; non-zero exit if they disagree");
  for (auto* sub : {ex, cc}) {
    sub->add_option("case", e.case_file, "TOML case file")->required();
    sub->add_option("--set", e.overrides, "Override a case key (repeatable), as for `static`");
    sub->add_option("--out", e.out_dir, "Output folder (default out/<case name>)");
    sub->add_flag("--quiet", e.quiet, "No progress output");
  }
  ex->add_option("--every", e.every,
                 "Write a frame to result.h5 every K steps (default: first and last only)")
      ->check(CLI::NonNegativeNumber);
  ex->add_option("--frame-times", e.frame_times,
                 "Also write a frame at the first step reaching each of these times (s), e.g. "
                 "--frame-times 10,25,50 (snapshots at set times: scripts/plot_fragments)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  ex->add_option("--history-every", e.history_every,
                 "Write a row of history.csv every K steps (default 10)")
      ->check(CLI::PositiveNumber);
  ex->add_option("--checkpoint-every", e.checkpoint_every,
                 "Write the whole state to OUT/checkpoint.h5 every K steps (atomically: a run "
                 "killed while writing keeps the previous one); `bdem resume OUT` goes on from it")
      ->check(CLI::PositiveNumber);

  bdem::app::ExplicitArgs re;
  re.every = re.history_every = re.checkpoint_every = -1; // -1: as the interrupted run had them
  auto* rs = app.add_subcommand(
      "resume", "Continue an explicit run from DIR/checkpoint.h5 (written with "
                "--checkpoint-every), into DIR: bit for bit the run that was interrupted");
  rs->add_option("dir", re.out_dir, "The interrupted run's output folder")->required();
  // The checks apply to given values only: the -1 above never passes them.
  rs->add_option("--every", re.every, "Frames every K steps (default: as the run had them)")
      ->check(CLI::NonNegativeNumber);
  rs->add_option("--history-every", re.history_every, "History rows every K steps")
      ->check(CLI::PositiveNumber);
  rs->add_option("--checkpoint-every", re.checkpoint_every, "Checkpoints every K steps")
      ->check(CLI::PositiveNumber);
  rs->add_flag("--quiet", re.quiet, "No progress output");
  const std::string exit_codes =
      "\nExit status: 0 done; 2 bad case file or option (or a time step above the stability "
      "limit); 3 model cannot be solved; 4 explicit run stopped by explicit.max_steps before "
      "static equilibrium; 5 crosscheck disagrees beyond its tolerances; 1 other failure.";
  ex->footer(
      "Outputs: summary.json, history.csv (step, time, wall_force, wall_displacement, nu, E, "
      "unbalanced_ratio, the energy books and broken bonds), result.h5 + result.xdmf (frames), "
      "checkpoint.h5 with --checkpoint-every." +
      exit_codes);
  rs->footer(
      "A checkpoint that is missing, damaged, edited or inconsistent (its checksums, counts, "
      "array lengths or case do not agree; one written by a bdem without checksums) is "
      "refused with exit status 2, naming the dataset or quantity." +
      exit_codes);
  cc->footer("Tolerances: |nu_explicit - nu_static| <= 0.002, |E_explicit/E_static - 1| <= 0.005, "
             "||u_explicit - u_static|| / ||u_static|| <= 0.01, and the explicit run must reach "
             "its static tolerance. Writes summary.json with a crosscheck section." +
             exit_codes);

  bdem::app::StrengthArgs sg;
  auto* sr = app.add_subcommand(
      "strength", "Run the case's material as a UCS to failure and as a Brazilian test (explicit, "
                  "bonds with a strength) and report both strengths and their ratio");
  sr->add_option("case", sg.case_file, "TOML case file (see cases/ucs_failure.toml)")->required();
  sr->add_option("--set", sg.overrides, "Override a case key (repeatable), as for `static`");
  sr->add_option("--out", sg.out_dir, "Output folder (default out/<case name>_strength)");
  sr->add_option("--every", sg.every, "Frames every K steps (default: first and last only)")
      ->check(CLI::NonNegativeNumber);
  sr->add_option("--history-every", sg.history_every, "History rows every K steps (default 10)")
      ->check(CLI::PositiveNumber);
  sr->add_flag("--quiet", sg.quiet, "No progress output");
  sr->add_flag("!--no-plot", sg.plot, "Do not call scripts/plot_strength");
  sg.plot_script = bdem::app::plot_script_path(argv[0], "plot_strength");
  sr->footer("Outputs: summary.json (compressive_strength, tensile_strength, ratio, and each "
             "run's summary), ucs_failure/ and brazilian/ (each a `bdem explicit` output folder), "
             "strength.png (stress-strain and broken bonds of both, by scripts/plot_strength)." +
             exit_codes);

  bdem::app::StaticArgs an;
  auto* az = app.add_subcommand("analyze", "Hyper-elastic (affine) analysis of the case's packing "
                                           "and bonds: elasticity tensor, isotropic part, closed "
                                           "forms (Sec. 2.2); solves nothing");
  az->add_option("case", an.case_file, "TOML case file")->required();
  az->add_option("--set", an.overrides, "Override a case key (repeatable), as for `static`");
  az->add_option("--out", an.out_dir, "Output folder for analysis.json (default out/<case name>)");

  bdem::app::SweepArgs sw;
  auto* sp = app.add_subcommand(
      "sweep", "Solve a case statically for every combination of the varied keys' values, "
               "reusing the packing, the bonds and the symbolic factorisation where they do not "
               "change; writes sweep.csv (and PNG plots when Python has matplotlib)");
  sp->add_option("case", sw.case_file, "TOML case file")->required();
  sp->add_option("--vary", sw.vary,
                 "KEY=V1,V2,... or KEY=START:STOP:STEP (STOP included); repeatable, the first "
                 "varies slowest")
      ->required();
  sp->add_option("--set", sw.overrides, "Override a case key for every point (repeatable)");
  sp->add_option("--out", sw.out_dir, "Output folder (default out/<case name>_sweep)");
  sp->add_flag("--quiet", sw.quiet, "No progress output");
  sp->add_flag("!--no-plot", sw.plot, "Do not call scripts/plot_sweep");
  sp->footer("Outputs: sweep.csv (point, status, the varied keys, every summary.json field "
             "flattened to dotted names, error), sweep.json, and plots from scripts/plot_sweep "
             "(nu_fit, nu, E_fit, E against the first varied key, one line per value of the "
             "others).\nExit status: 0 every point solved; 2 bad case file, --vary or --set "
             "(checked for every point before any solve); 3 some points could not be solved "
             "(listed, and recorded in sweep.csv); 1 other failure.");
  sw.plot_script = bdem::app::plot_script_path(argv[0]);

  bdem::app::CalibrateArgs ca;
  auto* cb = app.add_subcommand(
      "calibrate", "Find ks/kn and kn (and, if needed, a lower CN) so that the case's UCS gives "
                   "a target E and nu; writes the calibrated case file");
  cb->add_option("case", ca.case_file, "TOML case file")->required();
  cb->add_option("--E", ca.E, "Target Young's modulus (Pa)")->required();
  cb->add_option("--nu", ca.nu, "Target Poisson's ratio")->required();
  cb->add_option("--plane", ca.plane,
                 "Targets are plane stress (default) or plane strain "
                 "(E', nu', through Eq. 31-32)")
      ->check(CLI::IsMember({"stress", "strain"}));
  cb->add_option("--modulus", ca.modulus,
                 "E reading: eq30 (wall force over wall strain, default), internal (C-D "
                 "strain) or fit (central strain fit)")
      ->check(CLI::IsMember({"eq30", "internal", "fit"}));
  cb->add_option("--poisson", ca.poisson,
                 "nu reading: eq29 (points A-D, default) or fit (central strain fit)")
      ->check(CLI::IsMember({"eq29", "fit"}));
  cb->add_option("--set", ca.overrides, "Override a case key (repeatable)");
  cb->add_option("--out", ca.out_dir,
                 "Output folder for <case>_calibrated.toml and calibration.json (default "
                 "out/<case name>_calibrated)");
  cb->footer("Stops at |nu - target| <= 1e-3 and |E/target - 1| <= 1e-3. A 3D DLSM case "
             "(packing.type = \"cubic\"): ks/kn and kn by the closed form (Eq. 21-23, alpha = "
             "15/d), then one check solve of its UCS.\nExit status: 0 "
             "calibrated; 6 target unreachable for this packing (the message gives the reachable "
             "limit); 2 bad case file or option; 3 model cannot be solved; 1 other failure.");

  bdem::app::CompareArgs cp;
  auto* cm = app.add_subcommand(
      "compare", "Compare the particle model with continuum elasticity on the case's boundary "
                 "value problem (test.type = \"punch\"): constants from the UCS of the same "
                 "packing, FEM with them, both sampled along measure lines");
  cm->add_option("case", cp.case_file, "TOML case file (see cases/punch_t100.toml)")->required();
  cm->add_option("--set", cp.overrides, "Override a case key (repeatable)");
  cm->add_option("--out", cp.out_dir, "Output folder (default out/<case name>_compare)");
  cm->add_flag("!--no-plot", cp.plot, "Do not call scripts/plot_compare");
  cm->footer("Outputs: summary.json (constants, punch force from both, relative L2 difference "
             "per line and component, FEM refinement check), lines/*.csv (s, x, y, DEM ux uy, FEM "
             "ux uy, FEM at h/2), result.h5 + result.xdmf (the particle solution), compare.png."
             "\nExit status: 0 compared; 2 bad case file or option; 3 model cannot be solved; 1 "
             "other failure.");
  cp.plot_script = bdem::app::plot_script_path(argv[0], "plot_compare");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (const int stop = bdem::app::mpi_gate(app.get_subcommands().front()->get_name()); stop >= 0)
    return stop;
  if (st->parsed()) return bdem::app::run_static(s);
  if (ex->parsed()) return bdem::app::run_explicit(e);
  if (cc->parsed()) return bdem::app::run_crosscheck(e);
  if (sr->parsed()) return bdem::app::run_strength(sg);
  if (rs->parsed()) return bdem::app::run_resume(re);
  if (az->parsed()) return bdem::app::run_analyze(an);
  if (sp->parsed()) return bdem::app::run_sweep(sw);
  if (cb->parsed()) return bdem::app::run_calibrate(ca);
  if (cm->parsed()) return bdem::app::run_compare(cp);
  return 0;
}
