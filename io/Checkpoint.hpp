#pragma once
// Checkpoints of explicit runs: DIR/checkpoint.h5 holds every array of the run's SavedState
// (/real/<key>, /integer/<key>, with '.' for '/' in keys) and the case it runs (/case_toml, the
// complete case file text, /case_name and /case_file). It is written to a temporary, synced and
// renamed over the previous one, so a run killed while writing keeps the previous checkpoint whole.
//
// What is read is what was written, or nothing (format 2): every dataset is chunked with HDF5's
// Fletcher32 filter, which HDF5 checks on every read, and carries the SHA-256 of its values
// (attribute sha256); the root's attributes are the format (2), the case text's SHA-256
// (case_sha256) and the SHA-256 of every dataset's path, length and digest with the case's
// (content_sha256). The file's metadata (HDF5 1.10 format) carries HDF5's own checksums. A state
// with a NaN, or an infinity outside the history rows, is neither written nor read.
#include <filesystem>
#include <string>

#include "model/SavedState.hpp"

namespace bdem {

struct Checkpoint {
  SavedState state;
  std::string case_toml;
  std::string case_name; ///< the case's own name (its file's stem), for the resumed run's reports
  std::string case_file; ///< and the file it came from
};

/// Throws std::runtime_error, keeping the previous checkpoint, when the state is not finite.
void write_checkpoint(const std::filesystem::path& dir, const Checkpoint& c);
/// Throws CheckpointError saying what is missing, damaged or changed (the dataset or attribute);
/// the caller names the file. A checkpoint of format 1 (no checksums) is refused.
Checkpoint read_checkpoint(const std::filesystem::path& path);

/// Empty when every real array is finite (the history rows may hold infinities); otherwise the
/// first value that is not, with its key and index.
std::string nonfinite_value(const SavedState& s);

} // namespace bdem
