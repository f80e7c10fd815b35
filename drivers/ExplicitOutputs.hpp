#pragma once
// What every explicit driver (UCS, cutting, strength tests) writes as it runs, in one place: the
// frames of result.h5 (with the broken flags when bonds can break), history.csv, and the
// checkpoints `bdem resume` goes on from, which hold the solver's state, the history so far and
// whatever the driver adds of its own (peaks, sums), so a resumed run ends bit for bit where the
// uninterrupted one does.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "drivers/run_explicit.hpp"

namespace bdem {

/// What a driver returns when ExplicitRunOptions::stop_after stops it as if killed.
template <class Run>
Run stopped_run(const ExplicitSolver& s) {
  Run r;
  r.u = s.displacement();
  r.steps = s.steps();
  return r; // the temporaries go, the checkpoints stay
}

class ExplicitOutputs {
public:
  /// Restores the solver from o.resume (its history rows too), opens the files when o.out_dir is
  /// set and writes the first frame. `row` gives a history row of `columns` now (the energy
  /// books, kinetic_energy ... energy_unaccounted, and each segment wall's force, `<name>_fx` and
  /// `<name>_fy`, follow in every row); `save_driver`
  /// puts the driver's own state into a checkpoint (under "driver/...").
  ExplicitOutputs(const CaseConfig& c, const ExplicitRunOptions& o, const Model& m,
                  ExplicitSolver& s, std::vector<std::string> columns,
                  std::function<std::vector<double>()> row,
                  std::function<void(SavedState&)> save_driver);
  ~ExplicitOutputs();

  /// The checkpoint resumed from (the driver takes its "driver/..." state back), or null.
  const SavedState* resumed() const { return o_.resume ? &o_.resume->state : nullptr; }
  bool writes() const { return !o_.out_dir.empty(); }

  /// After each step: the history row, checkpoint and frame the options' cadences ask for.
  /// True when the run must stop here as if killed (ExplicitRunOptions::stop_after).
  bool after_step();
  /// Calls the driver's progress hook with p. When the hook throws (Ctrl-C or a callback's error
  /// in Python), the run is first checkpointed at this step (with checkpoint_every > 0, unless
  /// after_step just did), so that `bdem resume` goes on from where it stopped rather than from
  /// the last periodic checkpoint; then the exception goes on.
  void report(const std::function<void(const ExplicitProgress&)>& hook, const ExplicitProgress& p);
  /// A table (cut_surface.csv) staged with the run's other outputs; null when the run writes none.
  std::unique_ptr<HistoryCsv> table(const std::string& name,
                                    const std::vector<std::string>& columns);
  /// The last row and frame when the cadences missed them, then result.h5, history.csv and
  /// summary.json (j, with its `outputs`) staged and, unless the options' set is someone else's,
  /// committed: into the output folder, or into its partial/ when j's `stopped_by` is
  /// "max_steps" (j then says `"complete": false` and why, in `incomplete`: stopped before
  /// `end`, what the test's run runs to, e.g. "static equilibrium (explicit.tolerance)").
  void finish(const std::string& name, const std::string& end, nlohmann::json& j);

private:
  void record();
  void frame();
  void checkpoint();
  /// Refuses a resumed history that is not the rows its cadence gives up to its step.
  void check_history(const SavedState& st);
  const CaseConfig& c_;
  ExplicitRunOptions o_;
  const Model& m_;
  ExplicitSolver& s_;
  std::size_t columns_;
  std::function<std::vector<double>()> row_;
  std::function<void(SavedState&)> save_driver_;
  std::vector<double> history_rows_; ///< every row so far, for the checkpoints
  /// The step from which rows have come every o_.history_every steps, and the rows before it.
  std::vector<std::int64_t> history_since_{0, 0};
  std::size_t next_time_ = 0; ///< the first of o_.frame_times not yet reached
  long last_frame_ = -1;      ///< the step of the last frame written
  std::string case_text_;
  std::unique_ptr<OutputSet> own_; ///< the set of a run that commits its own outputs
  OutputSet* set_ = nullptr;
  std::string prefix_;
  std::unique_ptr<FrameWriter> frames_;
  std::unique_ptr<HistoryCsv> history_;
};

} // namespace bdem
