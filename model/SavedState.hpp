#pragma once
// Everything an explicit run needs to go on bit for bit, as named arrays: the solver, its
// contacts and walls, and the driver each put theirs in and take it back out. io/Checkpoint
// writes it to HDF5 as it is.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace bdem {

/// A checkpoint that cannot be resumed: damaged, edited, of another model or inconsistent in
/// itself. The message names the array (its key) or the file's dataset or attribute; the caller
/// names the file. `bdem resume` exits 2 on it: the checkpoint is bad input.
class CheckpointError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct SavedState {
  std::map<std::string, std::vector<double>> real;
  std::map<std::string, std::vector<std::int64_t>> integer;

  const std::vector<double>& reals(const std::string& key) const {
    const auto it = real.find(key);
    if (it == real.end()) throw CheckpointError("no '" + key + "'");
    return it->second;
  }
  const std::vector<std::int64_t>& ints(const std::string& key) const {
    const auto it = integer.find(key);
    if (it == integer.end()) throw CheckpointError("no '" + key + "'");
    return it->second;
  }
  /// The values of `key`, which must number `n`.
  template <class T>
  void take(const std::string& key, std::vector<T>& out, std::size_t n) const {
    if constexpr (std::is_floating_point_v<T>) {
      const auto& v = reals(key);
      check(key, v.size(), n);
      out.assign(v.begin(), v.end());
    } else {
      const auto& v = ints(key);
      check(key, v.size(), n);
      out.resize(v.size());
      for (std::size_t k = 0; k < v.size(); ++k)
        out[k] = static_cast<T>(v[k]);
    }
  }
  double scalar(const std::string& key) const {
    const auto& v = reals(key);
    check(key, v.size(), 1);
    return v[0];
  }
  std::int64_t count(const std::string& key) const {
    const auto& v = ints(key);
    check(key, v.size(), 1);
    return v[0];
  }
  template <class T>
  void put(const std::string& key, const std::vector<T>& v) {
    if constexpr (std::is_floating_point_v<T>)
      real[key].assign(v.begin(), v.end());
    else
      integer[key].assign(v.begin(), v.end());
  }
  void put(const std::string& key, double v) { real[key] = {v}; }
  void put_count(const std::string& key, std::int64_t v) { integer[key] = {v}; }
  /// The count `key`, which must lie in [least, most]; otherwise what it is and what it must be.
  std::int64_t count_in(const std::string& key, std::int64_t least, std::int64_t most) const {
    const std::int64_t v = count(key);
    if (v < least || v > most)
      throw CheckpointError("'" + key + "' is " + std::to_string(v) + ", it must lie in [" +
                            std::to_string(least) + ", " + std::to_string(most) + "]");
    return v;
  }

private:
  static void check(const std::string& key, std::size_t got, std::size_t want) {
    if (got != want)
      throw CheckpointError("'" + key + "' holds " + std::to_string(got) +
                            " values, the model needs " + std::to_string(want) +
                            " (a checkpoint of another model?)");
  }
};

} // namespace bdem
