#include "drivers/ExplicitOutputs.hpp"

#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "io/CaseFile.hpp"
#include "io/FrameWriter.hpp"
#include "io/History.hpp"
#include "io/OutputSet.hpp"
#include "model/Fragments.hpp"

namespace bdem {

ExplicitOutputs::ExplicitOutputs(const CaseConfig& c, const ExplicitRunOptions& o, const Model& m,
                                 ExplicitSolver& s, std::vector<std::string> columns,
                                 std::function<std::vector<double>()> row,
                                 std::function<void(SavedState&)> save_driver)
    : c_(c), o_(o), m_(m), s_(s), columns_(columns.size()), row_(std::move(row)),
      save_driver_(std::move(save_driver)) {
  if (o_.checkpoint_every > 0 && o_.out_dir.empty())
    throw std::invalid_argument("--checkpoint-every needs an output folder (--out)");
  if (o_.resume) {
    s_.restore(o_.resume->state);
    history_rows_ = o_.resume->state.reals("driver/history");
    if (o_.frame_times.empty() && o_.resume->state.real.count("driver/frame_times"))
      o_.frame_times = o_.resume->state.reals("driver/frame_times");
  }
  // Times already reached (a resumed run's) have had their frames.
  while (next_time_ < o_.frame_times.size() && o_.frame_times[next_time_] <= s_.time())
    ++next_time_;
  if (o_.checkpoint_every > 0)
    case_text_ = to_toml(c_, "the case of this checkpoint (bdem resume runs it)");
  if (!writes()) return;
  // After the driver's columns, the energy books and every segment wall's force (the disks'
  // push on it), in every row.
  for (const char* b : {"kinetic_energy", "elastic_energy", "wall_work", "gravity_work",
                        "damping_work", "friction_work", "breakage_energy", "energy_unaccounted"})
    columns.push_back(b);
  if (const SegmentContacts* w = s_.segment_walls())
    for (const SegmentWall& sw : w->walls()) {
      columns.push_back(sw.name + "_fx");
      columns.push_back(sw.name + "_fy");
    }
  columns_ = columns.size();
  if (o_.resume) check_history(o_.resume->state);
  if (o_.outputs) {
    set_ = o_.outputs;
    prefix_ = o_.output_prefix;
  } else {
    own_ = std::make_unique<OutputSet>(o_.out_dir);
    set_ = own_.get();
  }
  frames_ = std::make_unique<FrameWriter>(*set_, prefix_, m_);
  history_ = std::make_unique<HistoryCsv>(*set_, prefix_ + "history.csv", columns);
  frame();
  for (std::size_t r = 0; r + columns_ <= history_rows_.size(); r += columns_)
    history_->row(std::vector<double>(history_rows_.begin() + static_cast<long>(r),
                                      history_rows_.begin() + static_cast<long>(r + columns_)));
}

ExplicitOutputs::~ExplicitOutputs() = default;

void ExplicitOutputs::check_history(const SavedState& st) {
  // A row every `every` steps since step since[0], when there were since[1] rows.
  std::vector<std::int64_t> since;
  st.take("driver/history_since", since, 2);
  const std::int64_t every =
      st.count_in("driver/history_every", 1, std::numeric_limits<std::int64_t>::max());
  const std::int64_t steps = s_.steps();
  if (since[0] < 0 || since[0] > steps || since[1] < 0 || since[1] > since[0])
    throw CheckpointError("'driver/history_since' is step " + std::to_string(since[0]) + " with " +
                          std::to_string(since[1]) + " rows, at step " + std::to_string(steps));
  const std::int64_t rows = since[1] + steps / every - since[0] / every;
  if (history_rows_.size() != static_cast<std::size_t>(rows) * columns_)
    throw CheckpointError("'driver/history' holds " + std::to_string(history_rows_.size()) +
                          " values; at step " + std::to_string(steps) + " with a row every " +
                          std::to_string(every) + " steps it must hold " + std::to_string(rows) +
                          " rows of " + std::to_string(columns_));
  // A resumed run with another cadence counts its rows from here.
  history_since_ = every == o_.history_every ? since : std::vector<std::int64_t>{steps, rows};
}

void ExplicitOutputs::record() {
  std::vector<double> r = row_();
  const EnergyBalance e = s_.energy();
  r.insert(r.end(), {e.kinetic, e.elastic, e.work, e.gravity, e.damping, e.friction, e.breakage,
                     e.unaccounted()});
  if (const SegmentContacts* w = s_.segment_walls())
    for (const auto& f : w->wall_forces())
      r.insert(r.end(), {f.fx, f.fy});
  history_->row(r);
  if (o_.checkpoint_every > 0) history_rows_.insert(history_rows_.end(), r.begin(), r.end());
}

void ExplicitOutputs::frame() {
  last_frame_ = s_.steps();
  // The fragments as fragments.csv numbers them (0 the largest), so ParaView colours each piece.
  std::vector<int> fragment;
  if (m_.law.breakable()) fragment = find_fragments(m_.particles, m_.bonds, s_.broken()).of_disk;
  FrameScene scene;
  scene.fragment = m_.law.breakable() ? &fragment : nullptr;
  scene.walls = &s_.walls();
  frames_->write_frame(s_.steps(), s_.time(), s_.displacement(), s_.velocity(), s_.bond_forces(),
                       m_.law.breakable() ? &s_.broken() : nullptr, &scene);
}

void ExplicitOutputs::checkpoint() {
  Checkpoint cp;
  s_.save(cp.state);
  save_driver_(cp.state);
  cp.state.put("driver/history", history_rows_);
  cp.state.put("driver/history_since", history_since_);
  cp.state.put_count("driver/every", o_.every);
  cp.state.put_count("driver/history_every", o_.history_every);
  cp.state.put_count("driver/checkpoint_every", o_.checkpoint_every);
  cp.state.put("driver/frame_times", o_.frame_times);
  cp.case_toml = case_text_;
  cp.case_name = c_.name;
  cp.case_file = c_.file;
  write_checkpoint(o_.out_dir, cp);
}

bool ExplicitOutputs::after_step() {
  const long n = s_.steps();
  if (writes() && n % o_.history_every == 0) record();
  if (o_.checkpoint_every > 0 && n % o_.checkpoint_every == 0) checkpoint();
  if (o_.stop_after > 0 && n >= o_.stop_after) return true;
  bool at_time = false;
  while (next_time_ < o_.frame_times.size() && o_.frame_times[next_time_] <= s_.time())
    ++next_time_, at_time = true;
  if (writes() && ((o_.every > 0 && n % o_.every == 0) || at_time)) frame();
  return false;
}

void ExplicitOutputs::report(const std::function<void(const ExplicitProgress&)>& hook,
                             const ExplicitProgress& p) {
  try {
    hook(p);
  } catch (...) {
    // The state after this step's after_step, as a periodic checkpoint holds it.
    if (o_.checkpoint_every > 0 && s_.steps() % o_.checkpoint_every != 0) checkpoint();
    throw;
  }
}

std::unique_ptr<HistoryCsv> ExplicitOutputs::table(const std::string& name,
                                                   const std::vector<std::string>& columns) {
  if (!writes()) return nullptr;
  return std::make_unique<HistoryCsv>(*set_, prefix_ + name, columns);
}

void ExplicitOutputs::finish(const std::string& name, const std::string& end, nlohmann::json& j) {
  if (!writes()) return;
  const bool complete = j.value("stopped_by", "") != "max_steps";
  if (!complete) {
    j["complete"] = false;
    j["incomplete"] = "stopped by explicit.max_steps = " + std::to_string(c_.explicit_.max_steps) +
                      " before " + end;
  }
  const long n = s_.steps();
  if (n % o_.history_every != 0) record();
  if (last_frame_ != n) frame();
  if (m_.law.breakable()) {
    // Every fragment, largest first: the whole size distribution (summary.json has the 20
    // largest).
    const FragmentStats f =
        find_fragments(m_.particles, m_.bonds, s_.broken(), s_.displacement(), m_.layout);
    HistoryCsv csv(*set_, prefix_ + "fragments.csv", {"disks", "area", "cx", "cy", "aspect_ratio"});
    for (const Fragment& g : f.fragments)
      csv.row({static_cast<double>(g.disks), g.area, g.cx, g.cy, g.aspect_ratio});
    csv.finish();
    j["outputs"]["fragments"] = "fragments.csv";
  }
  finish_explicit_files(*frames_, *history_, name, s_.dt(), *set_, prefix_, j);
  if (!own_) return;
  if (complete)
    own_->commit();
  else
    own_->commit_partial();
}

} // namespace bdem
