#pragma once
// What the tests' reports (the lines a command prints) share.
#include <nlohmann/json.hpp>
#include <string>

namespace bdem {

/// printf into a string.
std::string printf_string(const char* format, ...) __attribute__((format(printf, 1, 2)));

/// How a run with explicit.start = "static" began (empty for any other start, or a resumed run).
std::string start_report(const nlohmann::json& summary);

/// A strength test's reading (ucs_failure, brazilian), as `bdem explicit` and `bdem strength`
/// print it.
std::string strength_report(const nlohmann::json& summary);

} // namespace bdem
