#include "io/CaseFile.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>

namespace bdem {
namespace {

enum class Kind { Integer, Number, String, StringList };

// A number's sane range. The bounds are far outside physical use, but together they keep every
// product the solvers form finite with room to spare (see kLength below), and they refuse what
// makes a run meaningless (a wall so stiff that its force loses all digits) before any work.
struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool holds(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const {
    std::string t = lo_open ? "(" : "[";
    t += short_number(lo);
    t += ", ";
    t += short_number(hi);
    t += hi_open ? ")" : "]";
    return t;
  }
  /// What `v` (outside the range) breaks: "must be >= 2" or "must be <= 100000".
  std::string problem(double v) const {
    const bool low = lo_open ? !(v > lo) : !(v >= lo);
    const std::string bound = low ? (lo_open ? "> " : ">= ") + short_number(lo)
                                  : (hi_open ? "< " : "<= ") + short_number(hi);
    return "must be " + bound + " (range " + text() + ")";
  }
  /// 1e-06 as 1e-6, 1e+24 as 1e24, 9223372036854775807 in full.
  static std::string short_number(double v) {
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
};

struct IntRange {
  std::int64_t lo, hi;
  std::string text() const {
    std::string t = "[";
    t += std::to_string(lo);
    t += ", ";
    t += std::to_string(hi);
    t += "]";
    return t;
  }
};

struct Key {
  Kind kind;
  std::string help;
  std::optional<Range> range;       ///< Number keys (every one has its range)
  IntRange int_range{0, 0};         ///< Integer keys
  std::vector<std::string> choices; ///< allowed strings (empty: any)
};

// Scales. Lengths from a micrometre to a thousand kilometres, stiffnesses from 1e-6 to 1e24 N/m,
// densities from 1e-3 to 1e6 kg/m^3, accelerations up to 1e6 m/s^2: the largest products the
// solvers form (a bond force kn * u <= 1e30 N, a rotational stiffness kn * d^2 <= 1e36 N m, a
// disk's weight rho * d^2 * g <= 1e24 N) stay below 1e40 even summed over 1e10 disks, so their
// squares in the residual norms (1e80) are far from double's 1e308, and the smallest (1e-18 N)
// far from its 1e-308.
constexpr double kLengthMin = 1e-6, kLengthMax = 1e6;
constexpr double kStiffMin = 1e-6, kStiffMax = 1e24;
constexpr double kStrengthMax = 1e13; ///< Pa: above any rock's or metal's (diamond ~1e11)
constexpr double kRatioMax = 1e3;     ///< ks/kn: nu approaches -1 from ks/kn ~ 1e2 on
constexpr double kFrictionMax = 1e3;  ///< a Coulomb coefficient beyond which nothing slips
constexpr double kSpeedMax = 1e4;     ///< m/s: above rock's P-wave speeds

Key number(std::string help, Range r) {
  return {Kind::Number, std::move(help), r, {}, {}};
}
Key integer(std::string help, std::int64_t lo, std::int64_t hi) {
  return {Kind::Integer, std::move(help), std::nullopt, {lo, hi}, {}};
}
Key text(std::string help, std::vector<std::string> choices = {}) {
  return {Kind::String, std::move(help), std::nullopt, {}, std::move(choices)};
}
Key list(std::string help, std::vector<std::string> choices = {}) {
  return {Kind::StringList, std::move(help), std::nullopt, {}, std::move(choices)};
}
// Disk sizes and boxes from a micrometre; the lengths set against them (a skin, a jaw, a depth of
// cut) from a nanometre.
Range length_at_least_micron() {
  return {kLengthMin, kLengthMax};
}
Range length() {
  return {1e-3 * kLengthMin, kLengthMax};
}
Range stiffness() {
  return {kStiffMin, kStiffMax};
}

// The seed goes to std::mt19937_64 as a uint64, which distinguishes every value; TOML integers
// are int64, so the non-negative ones are the seeds a case can name, all distinct.
constexpr std::int64_t kSeedMax = std::numeric_limits<std::int64_t>::max();
// Triangle packings: rows x N disks; the memory check (drivers/build_model) refuses what does not
// fit long before these, which keep N * rows and the row arithmetic inside int.
constexpr std::int64_t kRowsMax = 100000;

const std::map<std::string, Key>& schema() {
  static const std::map<std::string, Key> keys = {
      {"packing.type", text("particle arrangement", {"triangle", "random", "file"})},
      {"packing.width", number("random: box width (m), default 2000", length_at_least_micron())},
      {"packing.height", number("random: box height (m), default 2000", length_at_least_micron())},
      {"packing.rmin",
       number("random: smallest radius (m), default 5.2767", length_at_least_micron())},
      {"packing.rmax",
       number("random: largest radius (m), default 10.5533", length_at_least_micron())},
      {"packing.seed",
       integer("random: seed of std::mt19937_64 (same seed, same packing)", 0, kSeedMax)},
      {"packing.fraction", number("random: solid fraction, default 0.825", {0, 0.86, true})},
      {"packing.file", text("file: CSV (x, y, r per line) or a result.h5")},
      {"packing.N", integer("disks in the bottom row (triangle)", 2, kRowsMax)},
      {"packing.rows", integer("number of rows (triangle; default N)", 2, kRowsMax)},
      {"packing.diameter", number("disk diameter d (m)", length_at_least_micron())},
      {"packing.density", number("density (kg/m^3), default 2700", {1e-3, 1e6})},
      {"bonds.gap", number("dGap (m), Eq. 12; default 0.01 d", {0, kLengthMax})},
      {"bonds.target_cn",
       number("instead of bonds.gap: the contact number CN wanted", {0, 100, true})},
      {"bonds.kn", number("normal stiffness kn (N/m)", stiffness())},
      {"bonds.ks_ratio", number("shear stiffness ratio ks/kn", {0, kRatioMax})},
      {"bonds.dwr", number("sub-spring spacing factor dWR, Eq. 1", {0, 1})},
      {"bonds.shear_lever",
       text("lever arms of Eq. 11: mid_gap (default) or radius", {"mid_gap", "radius"})},
      {"bonds.rattlers", text("particles with fewer than 2 bonds: removed (repeatedly) or an error",
                              {"remove", "error"})},
      {"bonds.floppy",
       text("particles in mechanisms the bonds leave (found by the static solver's diagnosis): "
            "an error (default), removed (repeatedly), or zero: the static answer orthogonal to "
            "them",
            {"error", "remove", "zero"})},
      {"bonds.tensile_strength",
       number("explicit runs: tension cut-off of a sub-spring (Pa, docs/breakage.md); default: "
              "none",
              {0, kStrengthMax, true})},
      {"bonds.cohesion",
       number("explicit runs: Mohr-Coulomb cohesion of a sub-spring (Pa); default: none",
              {0, kStrengthMax, true})},
      {"bonds.friction_angle",
       number("explicit runs: Mohr-Coulomb friction angle (degrees), default 0",
              {0, 90, false, true})},
      {"contacts.enabled",
       text("explicit runs: disk-disk contacts (broken bonds' pairs and any disks that meet): "
            "auto (default: when bonds can break), yes or no",
            {"auto", "yes", "no"})},
      {"contacts.kn", number("contact normal stiffness (N/m), default bonds.kn", stiffness())},
      {"contacts.ks_ratio",
       number("contact shear stiffness ratio ks/kn, default bonds.ks_ratio", {0, kRatioMax})},
      {"contacts.friction",
       number("contact Coulomb friction coefficient, default 0.5", {0, kFrictionMax})},
      {"contacts.skin",
       number("contacts' Verlet skin (m), default half the mean radius; at most 5 mean "
              "diameters",
              length())},
      {"loads.gravity", number("gravitational acceleration along -y (m/s^2), default 0", {0, 1e6})},
      {"explicit.start",
       text("explicit runs with segment walls (cutting, ucs_failure, brazilian): begin at rest "
            "(default) or from the static equilibrium under the loads at time 0",
            {"rest", "static"})},
      {"walls.kn",
       number("disk-wall spring stiffness (N/m), default bonds.kn; at most 1e10 and at least "
              "1e-6 times bonds.kn",
              stiffness())},
      {"test.type", text("loading test", {"ucs", "punch", "cutting", "ucs_failure", "brazilian"})},
      {"test.max_strain",
       number("ucs_failure, brazilian: platen travel over specimen height (diameter) at which "
              "the run stops, default 0.05",
              {0, 1, true})},
      {"test.post_peak",
       number("ucs_failure, brazilian: the run stops once the stress has fallen below this "
              "fraction of its peak, default 0.5",
              {0, 1, false, true})},
      {"test.jaw_width",
       number("brazilian: flat jaws this wide (m), centred on the disk, instead of full-width "
              "platens",
              length())},
      {"test.platen_friction",
       number("ucs_failure, brazilian: Coulomb coefficient of the platens, default 0 "
              "(ucs_failure) or 0.5 (brazilian)",
              {0, kFrictionMax})},
      {"test.cut_depth",
       number("cutting: depth of cut below the block's top (m), default H/10", length())},
      {"test.cutter_angle",
       number("cutting: the cutter face's inclination from the vertical (degrees), default 30",
              {0, 80, false, true})},
      {"test.cutter_speed",
       number("cutting: cutter speed along +x (m/s), default 3", {0, kSpeedMax, true})},
      {"test.cut_length",
       number("cutting: distance the cutter's tip travels past the block's left face (m), "
              "default W/2",
              length())},
      {"test.punch_width", number("punch: width of the rigid punch (m), default W/5", length())},
      {"test.punch_center",
       number("punch: x of the punch's centre (m), default the specimen's middle",
              {-kLengthMax, kLengthMax})},
      {"test.supports", list("punch: frictionless walls holding the specimen, default [\"bottom\"]",
                             {"bottom", "left", "right"})},
      {"fem.element_size", number("compare: FEM element size (m), default the mean disk diameter",
                                  length_at_least_micron())},
      {"fem.element", text("compare: FEM element, default q9", {"q4", "q8", "q9"})},
      {"fem.plane",
       text("compare: FEM plane stress (Eq. 29-30 constants) or strain (Eq. 31-32), default "
            "stress",
            {"stress", "strain"})},
      {"compare.constants",
       text("compare: FEM constants from the UCS's Eq. 29-30 readings (eq29, default) or its "
            "central strain fit (fit: nu_fit, E_fit)",
            {"eq29", "fit"})},
      {"compare.lines",
       list("compare: measure lines \"y=VALUE\" (horizontal) or \"x=VALUE\" (vertical), in m; "
            "default [\"y=H/2\", \"x=W/4\"] of the specimen")},
      {"test.displacement", number("top-wall displacement, downwards (m)", {1e-12, kLengthMax})},
      {"test.velocity",
       number("explicit runs: top-wall speed (m/s), default 0.001", {1e-9, kSpeedMax})},
      {"solver.type",
       text("linear solver backend: cholmod (direct) or petsc (CG + multigrid by default; PETSc "
            "options through --petsc or PETSC_OPTIONS)",
            {"cholmod", "petsc"})},
      {"explicit.damping", number("Cundall local damping, default 0.5", {0, 1, false, true})},
      {"explicit.safety",
       number("time step as a fraction of the stability limit, default 0.8", {0, 1, true})},
      {"explicit.dt", number("time step (s); refused above the stability limit", {1e-20, 1e3})},
      {"explicit.tolerance",
       number("static when unbalanced-force ratio and KE/energy < this, default 1e-6",
              {1e-15, 1, false, true})},
      {"explicit.max_steps", integer("step cap, default 2000000", 1, 1000000000000)},
      {"solver.ordering",
       text("fill-reducing ordering of the particle graph (cholmod; petsc ignores it)",
            {"geometric", "nested_dissection", "amd", "cholmod"})},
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
    if (spec.kind == Kind::Integer) {
      // Read as int64 and checked there: through a double, 2^53 + 1 would become 2^53 and a
      // value past int's range would wrap (rows = 4294967302 gave 6 rows).
      const auto* i = n->as_integer();
      if (!i) throw CaseError(at + ": expected an integer, got " + type_name(*n));
      const std::int64_t v = i->get();
      const IntRange& r = spec.int_range;
      if (v < r.lo || v > r.hi)
        throw CaseError(at + ": must be " +
                        (v < r.lo ? ">= " + std::to_string(r.lo) : "<= " + std::to_string(r.hi)) +
                        " (range " + r.text() + "), got " + std::to_string(v));
      if constexpr (std::is_integral_v<T>) {
        static_assert(sizeof(T) >= sizeof(int));
        if (v < std::numeric_limits<T>::min() || v > std::numeric_limits<T>::max())
          throw std::logic_error(key + ": the range of the key is wider than its field's");
        out = static_cast<T>(v);
      }
      return;
    }
    double v;
    if (const auto* i = n->as_integer())
      v = static_cast<double>(i->get());
    else if (const auto* f = n->as_floating_point())
      v = f->get();
    else
      throw CaseError(at + ": expected a number, got " + type_name(*n));
    if (!std::isfinite(v)) throw CaseError(at + ": must be a finite number, got " + fmt(v));
    if (spec.range && !spec.range->holds(v))
      throw CaseError(at + ": " + spec.range->problem(v) + ", got " + fmt(v));
    if constexpr (std::is_floating_point_v<T>)
      out = v;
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

// The wall springs in series with the specimen: far stiffer than the bonds, the spring's share of
// the wall's travel falls below double's resolution and the wall force loses its digits (at 1e16
// times bonds.kn E read 6.6 times too high, at 1e21 zero); far softer, the specimen takes almost
// none of the travel and reads as a mechanism (1e-12 did).
constexpr double kWallRatioMin = 1e-6, kWallRatioMax = 1e10;
void check_wall_stiffness(const CaseConfig& c, const std::string& origin) {
  if (!c.walls.kn) return;
  const double ratio = *c.walls.kn / c.bonds.kn;
  if (ratio >= kWallRatioMin && ratio <= kWallRatioMax) return;
  std::ostringstream s;
  s << origin << ": walls.kn / bonds.kn = " << ratio << ": must lie in ["
    << Range::short_number(kWallRatioMin) << ", " << Range::short_number(kWallRatioMax)
    << "] (the wall force keeps its digits only between)";
  throw CaseError(s.str());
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
  check_wall_stiffness(c, origin);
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

void require_regular_file(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec); // follows links: a link to a file is fine
  if (ec) throw CaseError(path + ": cannot open the " + what + ": " + ec.message());
  const char* kind = nullptr;
  switch (st.type()) {
  case fs::file_type::regular:
    break;
  case fs::file_type::directory:
    kind = "a directory";
    break;
  case fs::file_type::fifo:
    kind = "a FIFO"; // opening it would wait for a writer
    break;
  case fs::file_type::character:
  case fs::file_type::block:
    kind = "a device";
    break;
  case fs::file_type::socket:
    kind = "a socket";
    break;
  default:
    kind = "not a regular file";
  }
  if (kind) throw CaseError(path + ": the " + what + " is " + kind + ", not a regular file");
}

CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides) {
  require_regular_file(path, "case file");
  // A case is a few hundred bytes; a huge file is a wrong path, not a case to read into memory.
  constexpr std::uintmax_t kMaxCaseBytes = std::uintmax_t{16} << 20;
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) > kMaxCaseBytes && !ec)
    throw CaseError(path + ": the case file is larger than 16 MiB: not a case file");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw CaseError(path +
                    ": cannot open the case file: " + std::generic_category().message(errno));
  std::stringstream s;
  s << in.rdbuf();
  if (in.bad()) throw CaseError(path + ": cannot read the case file");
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

std::vector<CaseKeyInfo> case_keys() {
  std::vector<CaseKeyInfo> out;
  for (const auto& [name, spec] : schema()) {
    CaseKeyInfo k;
    k.name = name;
    k.integer = spec.kind == Kind::Integer;
    k.numeric = k.integer || spec.kind == Kind::Number;
    if (spec.range) {
      k.lo = spec.range->lo;
      k.hi = spec.range->hi;
    } else if (k.integer) {
      k.int_lo = spec.int_range.lo;
      k.int_hi = spec.int_range.hi;
    }
    out.push_back(k);
  }
  return out;
}

std::string case_keys_help() {
  std::ostringstream s;
  for (const auto& [key, spec] : schema()) {
    s << "  " << key;
    for (std::size_t k = key.size(); k < 20; ++k)
      s << ' ';
    s << spec.help;
    if (spec.range) s << " " << spec.range->text();
    if (spec.kind == Kind::Integer) s << " " << spec.int_range.text();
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
