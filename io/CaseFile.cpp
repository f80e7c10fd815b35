#include "io/CaseFile.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

namespace bdem {
namespace {

enum class Kind { Integer, Number, String, StringList };

struct Key {
  Kind kind;
  std::string help;
  std::function<std::string(double)> check_number; ///< returns a problem, or "" when fine
  std::vector<std::string> choices;                ///< allowed strings (empty: any)
};

std::function<std::string(double)> positive() {
  return [](double v) { return v > 0 ? "" : "must be > 0"; };
}
std::function<std::string(double)> at_least(double lo) {
  return [lo](double v) {
    std::ostringstream s;
    s << "must be >= " << lo;
    return v >= lo ? std::string() : s.str();
  };
}
std::function<std::string(double)> within(double lo, double hi) {
  return [lo, hi](double v) {
    std::ostringstream s;
    s << "must lie in [" << lo << ", " << hi << "]";
    return v >= lo && v <= hi ? std::string() : s.str();
  };
}

std::function<std::string(double)> within_open(double lo, double hi) { // [lo, hi)
  return [lo, hi](double v) {
    std::ostringstream s;
    s << "must lie in [" << lo << ", " << hi << ")";
    return v >= lo && v < hi ? std::string() : s.str();
  };
}
std::function<std::string(double)> within_left_open(double lo, double hi) { // (lo, hi]
  return [lo, hi](double v) {
    std::ostringstream s;
    s << "must lie in (" << lo << ", " << hi << "]";
    return v > lo && v <= hi ? std::string() : s.str();
  };
}

const std::map<std::string, Key>& schema() {
  static const std::map<std::string, Key> keys = {
      {"packing.type", {Kind::String, "particle arrangement", {}, {"triangle", "random", "file"}}},
      {"packing.width", {Kind::Number, "random: box width (m), default 2000", positive(), {}}},
      {"packing.height", {Kind::Number, "random: box height (m), default 2000", positive(), {}}},
      {"packing.rmin",
       {Kind::Number, "random: smallest radius (m), default 5.2767", positive(), {}}},
      {"packing.rmax",
       {Kind::Number, "random: largest radius (m), default 10.5533", positive(), {}}},
      {"packing.seed", {Kind::Integer, "random: seed (same seed, same packing)", at_least(0), {}}},
      {"packing.fraction",
       {Kind::Number, "random: solid fraction, default 0.825", within_left_open(0, 0.86), {}}},
      {"packing.file", {Kind::String, "file: CSV (x, y, r per line) or a result.h5", {}, {}}},
      {"packing.N", {Kind::Integer, "disks in the bottom row (triangle)", at_least(2), {}}},
      {"packing.rows", {Kind::Integer, "number of rows (triangle; default N)", at_least(2), {}}},
      {"packing.diameter", {Kind::Number, "disk diameter d (m)", positive(), {}}},
      {"packing.density", {Kind::Number, "density (kg/m^3), default 2700", positive(), {}}},
      {"bonds.gap", {Kind::Number, "dGap (m), Eq. 12; default 0.01 d", at_least(0), {}}},
      {"bonds.target_cn",
       {Kind::Number, "instead of bonds.gap: the contact number CN wanted", positive(), {}}},
      {"bonds.kn", {Kind::Number, "normal stiffness kn (N/m)", positive(), {}}},
      {"bonds.ks_ratio", {Kind::Number, "shear stiffness ratio ks/kn", at_least(0), {}}},
      {"bonds.dwr", {Kind::Number, "sub-spring spacing factor dWR, Eq. 1", within(0, 1), {}}},
      {"bonds.shear_lever",
       {Kind::String,
        "lever arms of Eq. 11: mid_gap (default) or radius",
        {},
        {"mid_gap", "radius"}}},
      {"bonds.rattlers",
       {Kind::String,
        "particles with fewer than 2 bonds: removed (repeatedly) or an error",
        {},
        {"remove", "error"}}},
      {"bonds.floppy",
       {Kind::String,
        "particles in mechanisms the bonds leave (found by the static solver's diagnosis): an "
        "error (default), removed (repeatedly), or zero: the static answer orthogonal to them",
        {},
        {"error", "remove", "zero"}}},
      {"bonds.tensile_strength",
       {Kind::Number,
        "explicit runs: tension cut-off of a sub-spring (Pa, docs/breakage.md); default: none",
        positive(),
        {}}},
      {"bonds.cohesion",
       {Kind::Number,
        "explicit runs: Mohr-Coulomb cohesion of a sub-spring (Pa); default: none",
        positive(),
        {}}},
      {"bonds.friction_angle",
       {Kind::Number,
        "explicit runs: Mohr-Coulomb friction angle (degrees), default 0",
        within_open(0, 90),
        {}}},
      {"contacts.enabled",
       {Kind::String,
        "explicit runs: disk-disk contacts (broken bonds' pairs and any disks that meet): auto "
        "(default: when bonds can break), yes or no",
        {},
        {"auto", "yes", "no"}}},
      {"contacts.kn",
       {Kind::Number, "contact normal stiffness (N/m), default bonds.kn", positive(), {}}},
      {"contacts.ks_ratio",
       {Kind::Number,
        "contact shear stiffness ratio ks/kn, default bonds.ks_ratio",
        at_least(0),
        {}}},
      {"contacts.friction",
       {Kind::Number, "contact Coulomb friction coefficient, default 0.5", at_least(0), {}}},
      {"contacts.skin",
       {Kind::Number, "contacts' Verlet skin (m), default half the mean radius", positive(), {}}},
      {"loads.gravity",
       {Kind::Number, "gravitational acceleration along -y (m/s^2), default 0", at_least(0), {}}},
      {"explicit.start",
       {Kind::String,
        "explicit runs with segment walls (cutting, ucs_failure, brazilian): begin at rest "
        "(default) or from the static equilibrium under the loads at time 0",
        {},
        {"rest", "static"}}},
      {"walls.kn",
       {Kind::Number, "disk-wall spring stiffness (N/m), default bonds.kn", positive(), {}}},
      {"test.type",
       {Kind::String, "loading test", {}, {"ucs", "punch", "cutting", "ucs_failure", "brazilian"}}},
      {"test.max_strain",
       {Kind::Number,
        "ucs_failure, brazilian: platen travel over specimen height (diameter) at which the run "
        "stops, default 0.05",
        within_left_open(0, 1),
        {}}},
      {"test.post_peak",
       {Kind::Number,
        "ucs_failure, brazilian: the run stops once the stress has fallen below this fraction "
        "of its peak, default 0.5",
        within_open(0, 1),
        {}}},
      {"test.jaw_width",
       {Kind::Number,
        "brazilian: flat jaws this wide (m), centred on the disk, instead of full-width platens",
        positive(),
        {}}},
      {"test.platen_friction",
       {Kind::Number,
        "ucs_failure, brazilian: Coulomb coefficient of the platens, default 0 (ucs_failure) "
        "or 0.5 (brazilian)",
        at_least(0),
        {}}},
      {"test.cut_depth",
       {Kind::Number,
        "cutting: depth of cut below the block's top (m), default H/10",
        positive(),
        {}}},
      {"test.cutter_angle",
       {Kind::Number,
        "cutting: the cutter face's inclination from the vertical (degrees), "
        "default 30",
        within_open(0, 80),
        {}}},
      {"test.cutter_speed",
       {Kind::Number, "cutting: cutter speed along +x (m/s), default 3", positive(), {}}},
      {"test.cut_length",
       {Kind::Number,
        "cutting: distance the cutter's tip travels past the block's left face "
        "(m), default W/2",
        positive(),
        {}}},
      {"test.punch_width",
       {Kind::Number, "punch: width of the rigid punch (m), default W/5", positive(), {}}},
      {"test.punch_center",
       {Kind::Number, "punch: x of the punch's centre (m), default the specimen's middle", {}, {}}},
      {"test.supports",
       {Kind::StringList,
        "punch: frictionless walls holding the specimen, default [\"bottom\"]",
        {},
        {"bottom", "left", "right"}}},
      {"fem.element_size",
       {Kind::Number,
        "compare: FEM element size (m), default the mean disk diameter",
        positive(),
        {}}},
      {"fem.element", {Kind::String, "compare: FEM element, default q9", {}, {"q4", "q8", "q9"}}},
      {"fem.plane",
       {Kind::String,
        "compare: FEM plane stress (Eq. 29-30 constants) or strain (Eq. 31-32), default stress",
        {},
        {"stress", "strain"}}},
      {"compare.constants",
       {Kind::String,
        "compare: FEM constants from the UCS's Eq. 29-30 readings (eq29, default) or its central "
        "strain fit (fit: nu_fit, E_fit)",
        {},
        {"eq29", "fit"}}},
      {"compare.lines",
       {Kind::StringList,
        "compare: measure lines \"y=VALUE\" (horizontal) or \"x=VALUE\" (vertical), in m; "
        "default [\"y=H/2\", \"x=W/4\"] of the specimen",
        {},
        {}}},
      {"test.displacement", {Kind::Number, "top-wall displacement, downwards (m)", positive(), {}}},
      {"test.velocity",
       {Kind::Number, "explicit runs: top-wall speed (m/s), default 0.001", positive(), {}}},
      {"solver.type",
       {Kind::String,
        "linear solver backend: cholmod (direct) or petsc (CG + multigrid by default; PETSc "
        "options "
        "through --petsc or PETSC_OPTIONS)",
        {},
        {"cholmod", "petsc"}}},
      {"explicit.damping",
       {Kind::Number, "Cundall local damping, default 0.5", within_open(0, 1), {}}},
      {"explicit.safety",
       {Kind::Number,
        "time step as a fraction of the stability limit, default 0.8",
        within_left_open(0, 1),
        {}}},
      {"explicit.dt",
       {Kind::Number, "time step (s); refused above the stability limit", positive(), {}}},
      {"explicit.tolerance",
       {Kind::Number,
        "static when unbalanced-force ratio and KE/energy < this, default 1e-6",
        positive(),
        {}}},
      {"explicit.max_steps", {Kind::Integer, "step cap, default 2000000", at_least(1), {}}},
      {"solver.ordering",
       {Kind::String,
        "fill-reducing ordering of the particle graph (cholmod; petsc ignores it)",
        {},
        {"geometric", "nested_dissection", "amd", "cholmod"}}},
  };
  return keys;
}

std::string where(const std::string& origin, const toml::node& n) {
  const auto& src = n.source();
  if (src.begin.line == 0) return "--set";
  return origin + ":" + std::to_string(src.begin.line);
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
    if (!schema().count(key)) {
      std::string known;
      for (const auto& [name, _] : schema())
        known += (known.empty() ? "" : ", ") + name;
      throw CaseError(where(origin, node) + ": unknown key '" + key + "' (known keys: " + known +
                      ")");
    }
  }
}

class Reader {
public:
  Reader(const toml::table& t, std::string origin) : t_(t), origin_(std::move(origin)) {}

  template <class T>
  void get(const std::string& key, T& out) {
    const toml::node* n = t_.at_path(key).node();
    if (!n) return;
    const Key& spec = schema().at(key);
    const std::string at = where(origin_, *n) + ": " + key;
    if (spec.kind == Kind::StringList) {
      if constexpr (std::is_same_v<T, std::vector<std::string>>) {
        const auto* a = n->as_array();
        if (!a) throw CaseError(at + ": expected an array of strings, got " + type_name(*n));
        std::vector<std::string> v;
        for (const auto& e : *a) {
          const auto* s = e.as_string();
          if (!s) throw CaseError(at + ": expected strings in the array, got " + type_name(e));
          if (!spec.choices.empty() &&
              std::find(spec.choices.begin(), spec.choices.end(), s->get()) == spec.choices.end()) {
            std::string c;
            for (const auto& x : spec.choices)
              c += (c.empty() ? "" : ", ") + x;
            throw CaseError(at + ": '" + s->get() + "' is not one of: " + c);
          }
          v.push_back(s->get());
        }
        out = v;
      }
      return;
    }
    if (spec.kind == Kind::String) {
      if constexpr (std::is_same_v<T, std::string>) {
        const auto* s = n->as_string();
        if (!s) throw CaseError(at + ": expected a string, got " + type_name(*n));
        const std::string v = s->get();
        if (!spec.choices.empty() &&
            std::find(spec.choices.begin(), spec.choices.end(), v) == spec.choices.end()) {
          std::string c;
          for (const auto& x : spec.choices)
            c += (c.empty() ? "" : ", ") + x;
          throw CaseError(at + ": '" + v + "' is not one of: " + c);
        }
        out = v;
      }
      return;
    }
    double v;
    if (spec.kind == Kind::Integer) {
      const auto* i = n->as_integer();
      if (!i) throw CaseError(at + ": expected an integer, got " + type_name(*n));
      v = static_cast<double>(i->get());
    } else {
      if (const auto* i = n->as_integer())
        v = static_cast<double>(i->get());
      else if (const auto* f = n->as_floating_point())
        v = f->get();
      else
        throw CaseError(at + ": expected a number, got " + type_name(*n));
      if (!std::isfinite(v)) throw CaseError(at + ": must be a finite number, got " + fmt(v));
    }
    if (spec.check_number) {
      const std::string problem = spec.check_number(v);
      if (!problem.empty()) throw CaseError(at + ": " + problem + ", got " + fmt(v));
    }
    if constexpr (std::is_arithmetic_v<T>)
      out = static_cast<T>(v);
    else if constexpr (std::is_same_v<T, std::optional<double>>)
      out = v;
  }

private:
  static std::string fmt(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  static std::string type_name(const toml::node& n) {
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
  const toml::table& t_;
  std::string origin_;
};

void apply_override(toml::table& root, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError("--set " + kv + ": expected key=value, e.g. --set bonds.ks_ratio=0.2");
  const std::string key = kv.substr(0, eq), text = kv.substr(eq + 1);
  if (!schema().count(key)) throw CaseError("--set: unknown key '" + key + "'");
  // Take the value as TOML (numbers, booleans, quoted strings); a bare word is a string.
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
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
  Reader r(root, origin);
  CaseConfig c;
  c.file = origin;
  c.name = std::filesystem::path(origin).stem().string();
  r.get("packing.type", c.packing.type);
  r.get("packing.N", c.packing.N);
  r.get("packing.rows", c.packing.rows);
  r.get("packing.diameter", c.packing.diameter);
  r.get("packing.density", c.packing.density);
  r.get("packing.width", c.packing.width);
  r.get("packing.height", c.packing.height);
  r.get("packing.rmin", c.packing.rmin);
  r.get("packing.rmax", c.packing.rmax);
  r.get("packing.seed", c.packing.seed);
  r.get("packing.fraction", c.packing.fraction);
  r.get("packing.file", c.packing.file);
  if (c.packing.rmax < c.packing.rmin)
    throw CaseError(origin + ": packing.rmax must be >= packing.rmin");
  if (c.packing.type == "file") {
    if (c.packing.file.empty())
      throw CaseError(origin + ": packing.type = \"file\" needs packing.file");
    // Relative to the case file, so a case and its packing travel together.
    const std::filesystem::path f(c.packing.file);
    if (f.is_relative() && origin != "--set")
      c.packing.file = (std::filesystem::path(origin).parent_path() / f).string();
  }
  r.get("bonds.gap", c.bonds.gap);
  r.get("bonds.target_cn", c.bonds.target_cn);
  if (c.bonds.gap && c.bonds.target_cn)
    throw CaseError(origin + ": bonds.gap and bonds.target_cn both given: the one sets the other");
  r.get("bonds.kn", c.bonds.kn);
  r.get("bonds.ks_ratio", c.bonds.ks_ratio);
  r.get("bonds.dwr", c.bonds.dwr);
  r.get("bonds.shear_lever", c.bonds.shear_lever);
  r.get("bonds.rattlers", c.bonds.rattlers);
  r.get("bonds.floppy", c.bonds.floppy);
  r.get("bonds.tensile_strength", c.bonds.tensile_strength);
  r.get("bonds.cohesion", c.bonds.cohesion);
  r.get("bonds.friction_angle", c.bonds.friction_angle);
  r.get("contacts.enabled", c.contacts.enabled);
  r.get("contacts.kn", c.contacts.kn);
  r.get("contacts.ks_ratio", c.contacts.ks_ratio);
  r.get("contacts.friction", c.contacts.friction);
  r.get("contacts.skin", c.contacts.skin);
  r.get("walls.kn", c.walls.kn);
  r.get("loads.gravity", c.loads.gravity);
  r.get("explicit.start", c.explicit_.start);
  r.get("test.type", c.test.type);
  r.get("test.displacement", c.test.displacement);
  r.get("test.velocity", c.test.velocity);
  r.get("test.punch_width", c.test.punch_width);
  r.get("test.punch_center", c.test.punch_center);
  r.get("test.supports", c.test.supports);
  r.get("test.cut_depth", c.test.cut_depth);
  r.get("test.cutter_angle", c.test.cutter_angle);
  r.get("test.cutter_speed", c.test.cutter_speed);
  r.get("test.cut_length", c.test.cut_length);
  r.get("test.max_strain", c.test.max_strain);
  r.get("test.post_peak", c.test.post_peak);
  r.get("test.platen_friction", c.test.platen_friction);
  r.get("test.jaw_width", c.test.jaw_width);
  if (std::find(c.test.supports.begin(), c.test.supports.end(), "bottom") == c.test.supports.end())
    throw CaseError(origin + ": test.supports must include \"bottom\" (the punch pushes down)");
  r.get("fem.element_size", c.fem.element_size);
  r.get("fem.element", c.fem.element);
  r.get("fem.plane", c.fem.plane);
  r.get("compare.lines", c.compare.lines);
  r.get("compare.constants", c.compare.constants);
  for (const auto& l : c.compare.lines) {
    char axis = 0;
    double v = 0;
    if (!parse_measure_line(l, axis, v))
      throw CaseError(origin + ": compare.lines: '" + l +
                      "' is not \"y=VALUE\" or \"x=VALUE\" (m)");
  }
  r.get("explicit.damping", c.explicit_.damping);
  r.get("explicit.safety", c.explicit_.safety);
  r.get("explicit.dt", c.explicit_.dt);
  r.get("explicit.tolerance", c.explicit_.tolerance);
  r.get("explicit.max_steps", c.explicit_.max_steps);
  r.get("solver.type", c.solver.type);
  r.get("solver.ordering", c.solver.ordering);
  if (c.packing.N > 100000 || c.rows() > 100000)
    throw CaseError(origin + ": packing.N and packing.rows must be at most 100000");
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

CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(path + ": cannot open the case file");
  std::stringstream s;
  s << in.rdbuf();
  return parse_case(s.str(), path, overrides);
}

bool parse_measure_line(const std::string& spec, char& axis, double& value) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) return false;
  std::string a = spec.substr(0, eq), v = spec.substr(eq + 1);
  auto trim = [](std::string& t) {
    const auto b = t.find_first_not_of(" \t"), e = t.find_last_not_of(" \t");
    t = b == std::string::npos ? "" : t.substr(b, e - b + 1);
  };
  trim(a);
  trim(v);
  if (a != "x" && a != "y") return false;
  char* end = nullptr;
  value = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(value)) return false;
  axis = a[0];
  return true;
}

std::string case_keys_help() {
  std::ostringstream s;
  for (const auto& [key, spec] : schema()) {
    s << "  " << key;
    for (std::size_t k = key.size(); k < 20; ++k)
      s << ' ';
    s << spec.help;
    if (!spec.choices.empty()) {
      s << " [";
      for (std::size_t k = 0; k < spec.choices.size(); ++k)
        s << (k ? "|" : "") << spec.choices[k];
      s << "]";
    }
    s << "\n";
  }
  return s.str();
}

} // namespace bdem
