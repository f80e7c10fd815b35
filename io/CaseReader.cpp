// Reading a case: TOML text and --set overrides into a CaseConfig, every key through the table of
// io/CaseKeys (its type, range or allowed values), then the checks across keys (case_checks).
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>

#include "io/CaseKeys.hpp"
#include "io/case_checks.hpp"

namespace bdem {
namespace {

std::string where(const std::string& origin, const toml::node& n) {
  const auto& src = n.source();
  if (src.begin.line == 0) return "--set";
  return origin + ":" + std::to_string(src.begin.line);
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
  case toml::node_type::string:
    return "a string";
  case toml::node_type::integer:
    return "an integer";
  case toml::node_type::floating_point:
    return "a floating-point number";
  case toml::node_type::boolean:
    return "a boolean";
  case toml::node_type::array:
    return "an array";
  case toml::node_type::table:
    return "a table";
  default:
    return "a date or time";
  }
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Walks every leaf, so an unknown key anywhere in the file is an error, not silently ignored.
void check_keys(const toml::table& t, const std::string& prefix, const std::string& origin) {
  for (const auto& [k, node] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      check_keys(*sub, key, origin);
      continue;
    }
    if (!find_case_key(key)) {
      std::string known;
      for (const CaseKey& c : case_key_table())
        known += (known.empty() ? "" : ", ") + c.path;
      throw CaseError(where(origin, node) + ": unknown key '" + key + "' (known keys: " + known +
                      ")");
    }
  }
}

// One key's node into its field; `at` ("case.toml:3: bonds.kn") starts every message.
class ValueReader {
public:
  ValueReader(const CaseKey& key, const toml::node& node, std::string at)
      : key_(key), n_(node), at_(std::move(at)) {}

  void operator()(double& out) const { out = number(); }
  void operator()(std::optional<double>& out) const { out = number(); }
  template <class Int>
  requires std::is_integral_v<Int>
  void operator()(Int& out) const {
    // Read as int64 and checked there: through a double, 2^53 + 1 would become 2^53 and a
    // value past int's range would wrap (rows = 4294967302 gave 6 rows). The table makes sure
    // that the range fits the field.
    const auto* i = n_.as_integer();
    if (!i) throw CaseError(at_ + ": expected an integer, got " + type_name(n_));
    const std::int64_t v = i->get();
    const IntegerRange& r = *key_.irange;
    if (v < r.lo || v > r.hi)
      throw CaseError(at_ + ": must be " +
                      (v < r.lo ? ">= " + std::to_string(r.lo) : "<= " + std::to_string(r.hi)) +
                      " (range " + r.text() + "), got " + std::to_string(v));
    out = static_cast<Int>(v);
  }
  void operator()(std::string& out) const {
    const auto* s = n_.as_string();
    if (!s) throw CaseError(at_ + ": expected a string, got " + type_name(n_));
    out = allowed(s->get());
  }
  void operator()(std::vector<std::string>& out) const {
    const auto* a = n_.as_array();
    if (!a) throw CaseError(at_ + ": expected an array of strings, got " + type_name(n_));
    std::vector<std::string> v;
    for (const auto& e : *a) {
      const auto* s = e.as_string();
      if (!s) throw CaseError(at_ + ": expected strings in the array, got " + type_name(e));
      v.push_back(allowed(s->get()));
    }
    out = v;
  }

private:
  double number() const {
    double v;
    if (const auto* i = n_.as_integer())
      v = static_cast<double>(i->get());
    else if (const auto* f = n_.as_floating_point())
      v = f->get();
    else
      throw CaseError(at_ + ": expected a number, got " + type_name(n_));
    if (!std::isfinite(v)) throw CaseError(at_ + ": must be a finite number, got " + fmt(v));
    if (!key_.range->holds(v))
      throw CaseError(at_ + ": " + key_.range->problem(v) + ", got " + fmt(v));
    return v;
  }
  const std::string& allowed(const std::string& v) const {
    const auto& c = key_.choices;
    if (c.empty() || std::find(c.begin(), c.end(), v) != c.end()) return v;
    std::string list;
    for (const auto& x : c)
      list += (list.empty() ? "" : ", ") + x;
    throw CaseError(at_ + ": '" + v + "' is not one of: " + list);
  }
  const CaseKey& key_;
  const toml::node& n_;
  std::string at_;
};

void apply_override(toml::table& root, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError("--set " + kv + ": expected key=value, e.g. --set bonds.ks_ratio=0.2");
  const std::string key = kv.substr(0, eq), text = kv.substr(eq + 1);
  if (!find_case_key(key)) throw CaseError("--set: unknown key '" + key + "'");
  // Take the value as TOML (numbers, booleans, quoted strings); a bare word is a string.
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error& e) {
    // What starts like a number is meant as one: 99999999999999999999 (past int64) is an error,
    // not the string "99999999999999999999".
    if (text.find_first_of("0123456789+-.") == 0)
      throw CaseError("--set: " + key + ": '" + text + "' is not a TOML number (" +
                      std::string(e.description()) + ")");
    parsed.insert_or_assign("v", text);
  }
  toml::table* t = &root;
  std::string rest = key;
  for (auto dot = rest.find('.'); dot != std::string::npos; dot = rest.find('.')) {
    const std::string part = rest.substr(0, dot);
    rest = rest.substr(dot + 1);
    auto* sub = (*t)[part].as_table();
    if (!sub) {
      t->insert_or_assign(part, toml::table{});
      sub = (*t)[part].as_table();
    }
    t = sub;
  }
  // Re-created nodes carry no source position, which is how messages tell them from file keys.
  toml::node& v = *parsed.get("v");
  v.visit([&](auto&& val) {
    using V = std::decay_t<decltype(val)>;
    if constexpr (toml::is_value<V>) {
      t->insert_or_assign(rest, toml::value(val.get()));
    } else if constexpr (std::is_same_v<V, toml::array>) {
      toml::array copy; // element by element, so that no source positions come along
      for (const auto& e : val)
        e.visit([&](auto&& x) {
          if constexpr (toml::is_value<std::decay_t<decltype(x)>>) copy.push_back(x.get());
        });
      t->insert_or_assign(rest, std::move(copy));
    } else {
      t->insert_or_assign(rest, text);
    }
  });
}

CaseConfig from_table(toml::table& root, const std::string& origin,
                      const std::vector<std::string>& overrides) {
  for (const auto& kv : overrides)
    apply_override(root, kv);
  check_keys(root, "", origin);
  CaseConfig c;
  c.file = origin;
  c.name = std::filesystem::path(origin).stem().string();
  for (const CaseKey& key : case_key_table()) {
    const toml::node* n = root.at_path(key.path).node();
    if (!n) continue; // the field keeps its default
    const ValueReader read(key, *n, where(origin, *n) + ": " + key.path);
    std::visit([&](const auto& f) { read(f.of(c)); }, key.field);
  }
  // Keys that mean nothing with the others given (packing.nx without a cubic packing): refused,
  // since a key silently ignored is a case that does not say what runs.
  for (const CaseKey& key : case_key_table()) {
    const toml::node* n = root.at_path(key.path).node();
    if (n && key.accepted_if && !key.accepted_if(c))
      throw CaseError(where(origin, *n) + ": " + key.path + " is only for " + key.accepted_text +
                      " (packing.type = \"" + c.packing.type + "\")");
  }
  check_case(c, origin);
  return c;
}

} // namespace

CaseConfig parse_case(const std::string& text, const std::string& origin,
                      const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << origin << ":" << e.source().begin.line << ":" << e.source().begin.column
      << ": malformed TOML: " << e.description();
    throw CaseError(s.str());
  }
  return from_table(root, origin, overrides);
}

} // namespace bdem
