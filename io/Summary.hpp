#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace bdem {

/// Writes JSON to `path` through a temporary in the same folder and a rename, so a reader never
/// sees half a file and a failed run keeps the previous one.
void write_json_atomic(const std::string& path, const nlohmann::json& j);
/// The same for any text (CSV tables).
void write_text_atomic(const std::string& path, const std::string& text);

} // namespace bdem
