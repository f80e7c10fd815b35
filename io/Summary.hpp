#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace bdem {

/// Whether this process writes result files (default yes). Under mpirun every rank runs the same
/// command on the same data; the `bdem` program turns this off on all ranks but 0 at start, so
/// one copy of each file is written. Every writer in io/ consults it.
void set_writes_files(bool on);
bool writes_files();

/// Writes JSON to `path` through a temporary in the same folder and a rename, so a reader never
/// sees half a file and a failed run keeps the previous one: for a run whose only output is this
/// one file. A run with several outputs stages them in an OutputSet.
void write_json_atomic(const std::string& path, const nlohmann::json& j);
/// The same for any text (CSV tables).
void write_text_atomic(const std::string& path, const std::string& text);

} // namespace bdem
