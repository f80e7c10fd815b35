// Writing a case back as TOML (generated cases: `bdem calibrate`; the case of a checkpoint).
// Every key of the table is written out, so a written case needs no defaults to mean what it
// meant.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "io/CaseKeys.hpp"

namespace bdem {
namespace {
std::string toml_number(double v) {
  char buf[64];
  for (int digits = 1; digits <= 17; ++digits) { // the shortest text that reads back exactly
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string t = buf;
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0"; // a float stays a float
  return t;
}

std::string toml_string(const std::string& v) {
  std::string q = "\"";
  for (char ch : v) {
    if (ch == '"' || ch == '\\') q += '\\';
    q += ch;
  }
  return q + "\"";
}

// The field's value as TOML; empty for an unset optional.
struct TomlValue {
  std::string operator()(double v) const { return toml_number(v); }
  std::string operator()(const std::optional<double>& v) const { return v ? toml_number(*v) : ""; }
  std::string operator()(int v) const { return std::to_string(v); }
  std::string operator()(long v) const { return std::to_string(v); }
  std::string operator()(const std::string& v) const { return toml_string(v); }
  std::string operator()(const std::vector<std::string>& v) const {
    std::string t = "[";
    for (std::size_t i = 0; i < v.size(); ++i)
      t += (i ? ", " : "") + toml_string(v[i]);
    return t + "]";
  }
};

// The defaults that follow from other keys, made explicit, so that the written case means the
// same to a bdem whose defaults differ; and the packing file found from anywhere.
CaseConfig as_written(const CaseConfig& c) {
  CaseConfig w = c;
  w.packing.rows = c.rows();
  if (c.bonds.target_cn || !c.bonds.pairs.empty())
    w.bonds.gap.reset(); // the contact number sets the gap; given pairs need none
  else
    w.bonds.gap = c.dgap();
  if (c.packing.type == "file") w.packing.file = std::filesystem::absolute(c.packing.file).string();
  if (!c.bonds.pairs.empty()) w.bonds.pairs = std::filesystem::absolute(c.bonds.pairs).string();
  return w;
}
} // namespace

std::string to_toml(const CaseConfig& c, const std::string& header_comment) {
  std::ostringstream s;
  std::istringstream comment(header_comment);
  for (std::string line; std::getline(comment, line);)
    s << "# " << line << "\n";
  const CaseConfig w = as_written(c);
  std::string section;
  for (const CaseKey& key : case_key_table()) {
    if (key.written_if && !key.written_if(w)) continue;
    const std::string value =
        std::visit([&](const auto& f) { return TomlValue{}(f.of_const(w)); }, key.field);
    if (value.empty()) continue;
    if (key.section() != section) {
      section = key.section();
      s << "\n[" << section << "]\n";
    }
    s << key.name() << " = " << value << "\n";
  }
  return s.str();
}

} // namespace bdem
