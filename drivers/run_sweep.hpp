#pragma once
// Parameter sweeps of a static case: the product of the values of every varied key, solved one
// after another in one StaticSession, so that points sharing a packing, a bond network or a
// stiffness pattern share its generation, its bonds and its symbolic factorisation.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace bdem {

/// One varied key and its values, as TOML value text (numbers, or words taken as strings).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

/// "KEY=V1,V2,..." or "KEY=START:STOP:STEP" (numbers; STOP included when a whole number of steps
/// reaches it to 1e-9 of a step). Throws CaseError naming the --vary and the problem.
SweepAxis parse_vary(const std::string& spec);

/// The product of the axes' values, the first axis varying slowest; each point is a list of
/// "key=value" overrides.
std::vector<std::vector<std::string>> sweep_points(const std::vector<SweepAxis>& axes);

struct SweepOptions {
  std::string case_file;
  std::vector<std::string> overrides; ///< --set, applied before the varied keys
  std::vector<SweepAxis> axes;
  std::string out_dir; ///< sweep.csv and sweep.json are rewritten after every point
  /// Called after each point with (points done, points in all, that point's label).
  std::function<void(std::size_t, std::size_t, const std::string&)> progress;
};

struct SweepResult {
  nlohmann::json points = nlohmann::json::array(); ///< {point, status, error?, vary, summary}
  std::size_t failed = 0;
  int analyses = 0, packings_built = 0, networks_formed = 0;
  double seconds = 0;
};

/// Checks every point's case first (a bad key or value stops the sweep before any solve), then
/// solves them; a point whose model cannot be solved is recorded with its error and the sweep
/// goes on.
SweepResult run_sweep(const SweepOptions& o);

/// One row per point: point, status, the varied keys, then every summary field flattened to
/// dotted names (parameters.kn, seconds.total, walls.top.fx, ...), then error.
std::string sweep_csv(const std::vector<SweepAxis>& axes, const nlohmann::json& points);

} // namespace bdem
