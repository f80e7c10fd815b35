#pragma once
// Checkpoints of explicit runs: DIR/checkpoint.h5 holds every array of the run's SavedState
// (/real/<key>, /integer/<key>, with '.' for '/' in keys) and the case it runs (/case_toml, the
// complete case file text, /case_name and /case_file). It is written to a temporary, synced and
// renamed over the previous one, so a run killed while writing keeps the previous checkpoint whole.
#include <filesystem>
#include <string>

#include "explicit/SavedState.hpp"

namespace bdem {

struct Checkpoint {
  SavedState state;
  std::string case_toml;
  std::string case_name; ///< the case's own name (its file's stem), for the resumed run's reports
  std::string case_file; ///< and the file it came from
};

void write_checkpoint(const std::filesystem::path& dir, const Checkpoint& c);
/// Throws std::runtime_error naming the file and what is missing or wrong.
Checkpoint read_checkpoint(const std::filesystem::path& path);

} // namespace bdem
