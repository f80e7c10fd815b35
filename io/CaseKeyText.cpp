// The case keys as text: their ranges (in messages, --help and docs/case-files.md), their types
// and defaults (docs and --help), and the --help list of keys.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "io/CaseKeys.hpp"

namespace bdem {

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  std::string t = buf;
  const auto e = t.find('e');
  if (e == std::string::npos) return t;
  std::string mant = t.substr(0, e), ex = t.substr(e + 1);
  const bool neg = ex[0] == '-';
  ex = ex.substr(1);
  ex.erase(0, std::min(ex.find_first_not_of('0'), ex.size() - 1));
  return mant + "e" + (neg ? "-" : "") + ex;
}

// Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on "(" + std::string.
std::string NumberRange::text() const {
  std::string t = lo_open ? "(" : "[";
  t += short_number(lo);
  t += ", ";
  t += short_number(hi);
  t += hi_open ? ")" : "]";
  return t;
}

std::string NumberRange::problem(double v) const {
  const bool low = lo_open ? !(v > lo) : !(v >= lo);
  const std::string bound = low ? (lo_open ? "> " : ">= ") + short_number(lo)
                                : (hi_open ? "< " : "<= ") + short_number(hi);
  return "must be " + bound + " (range " + text() + ")";
}

std::string IntegerRange::text() const {
  std::string t = "[";
  t += std::to_string(lo);
  t += ", ";
  t += std::to_string(hi);
  t += "]";
  return t;
}

namespace {
// "`\"a\"`, `\"b\"` or `\"c\"`"
std::string quoted_choices(const std::vector<std::string>& choices) {
  std::string t;
  for (std::size_t k = 0; k < choices.size(); ++k) {
    if (k) t += k + 1 == choices.size() ? " or " : ", ";
    t += "`\"" + choices[k] + "\"`";
  }
  return t;
}

// The field's initial value as TOML would give it, or default_text.
std::string default_value(const CaseKey& key, bool markdown) {
  if (!key.default_text.empty()) return key.default_text;
  const CaseConfig defaults;
  const std::string tick = markdown ? "`" : "";
  return std::visit(
      [&](const auto& f) -> std::string {
        const auto& v = f.of_const(defaults);
        using T = std::remove_cvref_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>)
          return short_number(v);
        else if constexpr (std::is_integral_v<T>)
          return std::to_string(v);
        else if constexpr (std::is_same_v<T, std::string>)
          return tick + "\"" + v + "\"" + tick;
        else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
          std::string t = "[";
          for (std::size_t k = 0; k < v.size(); ++k)
            t += (k ? ", \"" : "\"") + v[k] + "\"";
          return tick + t + "]" + tick;
        } else
          return "none"; // optional keys have their default_text (checked with the table)
      },
      key.field);
}
} // namespace

std::string CaseKey::type_markdown() const {
  if (range) return "number in " + range->text();
  if (irange) return "integer in " + irange->text();
  if (is_list()) return "array of " + (choices.empty() ? "strings" : quoted_choices(choices));
  return choices.empty() ? "string" : quoted_choices(choices);
}

std::string CaseKey::default_markdown() const {
  return default_value(*this, true);
}

std::string CaseKey::default_plain() const {
  return default_value(*this, false);
}

std::string case_keys_help() {
  std::size_t width = 0;
  for (const CaseKey& k : case_key_table())
    width = std::max(width, k.path.size());
  std::ostringstream s;
  for (const CaseKey& k : case_key_table()) {
    s << "  " << k.path << std::string(width + 2 - k.path.size(), ' ') << k.help;
    if (k.range) s << " " << k.range->text();
    if (k.irange) s << " " << k.irange->text();
    if (!k.choices.empty()) {
      s << " [";
      for (std::size_t c = 0; c < k.choices.size(); ++c)
        s << (c ? "|" : "") << k.choices[c];
      s << "]";
    }
    s << "; default " << k.default_plain() << "\n";
  }
  return s.str();
}

} // namespace bdem
