#pragma once
// The UCS run by the explicit damped solver: the top wall moves at test.velocity until
// test.displacement, then holds, and the run stops at static equilibrium (unbalanced-force ratio
// and kinetic energy over stored energy below explicit.tolerance) or at explicit.max_steps, which
// the result says. And the cross-check of that against the static solve of the same model.
#include <algorithm>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "drivers/run_case.hpp"
#include "explicit/ExplicitSolver.hpp"
#include "io/Checkpoint.hpp"
#include "model/Fragments.hpp"

namespace bdem {

class OutputSet;

struct ExplicitProgress {
  long step, max_steps;
  double time, wall_displacement, unbalanced_ratio, kinetic_energy;
  bool loading; ///< the wall is still moving
  double target_displacement, tolerance;
};

struct ExplicitRunOptions {
  std::string out_dir;             ///< empty: write nothing
  long every = 0;                  ///< a frame every `every` steps (0: first and last only)
  long history_every = 10;         ///< a history row every this many steps
  std::vector<double> frame_times; ///< frames also at the first step reaching each (s, ascending)
  std::function<void(const ExplicitProgress&)> progress; ///< called now and then
  /// DIR/checkpoint.h5 every this many steps (0: never); needs out_dir.
  long checkpoint_every = 0;
  /// Go on from this checkpoint (`bdem resume`): the same case, from its step on.
  const Checkpoint* resume = nullptr;
  /// Stop after this step as if killed there, nothing written but the checkpoints (for tests of
  /// resuming; 0: run to the end).
  long stop_after = 0;
  /// The set the run's outputs are staged in, committed by its owner (`bdem strength` runs two
  /// tests into one set); null: the run commits a set of its own in out_dir.
  OutputSet* outputs = nullptr;
  std::string output_prefix; ///< with `outputs`: the outputs' folder inside it ("ucs_failure/")

  /// A command's frame and history controls, as both front ends (the CLI, `import bdem`) take
  /// them: history at least every step, frame times in order; no progress hook yet.
  static ExplicitRunOptions controls(const std::string& out, long every, long history_every,
                                     long checkpoint_every, std::vector<double> frame_times) {
    ExplicitRunOptions o;
    o.out_dir = out;
    o.every = every;
    o.history_every = history_every < 1 ? 1 : history_every;
    o.checkpoint_every = checkpoint_every;
    o.frame_times = std::move(frame_times);
    std::sort(o.frame_times.begin(), o.frame_times.end());
    return o;
  }
};

struct ExplicitRun {
  Model model;
  std::vector<double> u; ///< at the end: the layout's components per particle
  UcsMeasures measures;
  long steps = 0;
  bool converged = false; ///< reached the static tolerance (else stopped by max_steps)
  double dt = 0, critical_dt = 0, seconds = 0;
  nlohmann::json summary;
};

ExplicitRun run_explicit_case(const CaseConfig& c, const ExplicitRunOptions& o);

/// The case's explicit parameters: damping, time step, and contacts when contacts_on(); the keys
/// bounded by the model's size (contacts.skin) are checked against `m`.
ExplicitParams explicit_params(const CaseConfig& c, const Model& m);

class FrameWriter;
class HistoryCsv;
/// The end of an explicit run's files: result.h5 (with summary j's parameters) and history.csv
/// finished, then summary.json (with its `outputs`) staged as PREFIX summary.json in `set`.
void finish_explicit_files(FrameWriter& frames, HistoryCsv& history, const std::string& name,
                           double dt, OutputSet& set, const std::string& prefix, nlohmann::json& j);

/// summary.json's head for a test on the whole model m: `case`, `file`, `test`, `particles`,
/// `bonds`, `CN`, `parameters`.
nlohmann::json summary_head(const CaseConfig& c, const Model& m);

/// summary.json's `solver`, `start` (how the run began, static_start.hpp's begin_run), `steps`,
/// `time`, `dt` and `critical_dt`.
void add_run_summary(const ExplicitSolver& s, const nlohmann::json& start, nlohmann::json& j);

/// summary.json's `broken_bonds`, `energy`, `contacts` and, with breakable bonds, `fragments`
/// and `fracture_length` at the solver's last step.
/// Returns the fragments it read (none when the bonds cannot break).
FragmentStats add_breakage_summary(const Model& m, const ExplicitSolver& s, nlohmann::json& j);
/// summary.json's `fragments` (count, the largest, the largest chip, the 20 largest sizes) and
/// `fracture_length` of `f`.
void add_fragment_summary(const FragmentStats& f, nlohmann::json& j);

/// summary.json's lines of an explicit run to rest (the UCS's, 2D and 3D): `solver`, `steps`,
/// `time`, `dt`, `critical_dt`, `converged`, `stopped_by`, `unbalanced_ratio`, the breakage
/// summary and the `explicit` parameters (`velocity`: the platen's speed).
void add_rest_run_summary(const Model& m, const ExplicitSolver& s, const ExplicitParams& p,
                          bool converged, double tolerance, long max_steps, double velocity,
                          nlohmann::json& j);

/// Agreement the cross-check demands (documented in docs/explicit.md).
struct CrosscheckTolerance {
  double nu = 0.002, E_relative = 0.005, u_rel_l2 = 0.01;
};

struct Crosscheck {
  StaticRun static_run;
  ExplicitRun explicit_run;
  double u_rel_l2 = 0;
  bool agrees = false;
  nlohmann::json summary;
};

Crosscheck run_crosscheck(const CaseConfig& c, const ExplicitRunOptions& o,
                          const CrosscheckTolerance& tol = {});

/// ||ue - us|| / ||us|| over the translations of two full vectors of `layout` (0 when us is 0).
double translation_rel_l2(const std::vector<double>& us, const std::vector<double>& ue,
                          const DofLayout& layout);
/// The cross-check's summary j into out_dir (nothing when empty): committed when the solves
/// agree, else into its partial/ with `complete` false and why (`converged`: the explicit run
/// reached its tolerance).
void write_crosscheck(const std::string& out_dir, bool agrees, bool converged, nlohmann::json& j);

} // namespace bdem
