#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "io/CaseFile.hpp"

// Writing a case back as TOML (generated cases: `bdem calibrate`). Every key is written out, so a
// written case needs no defaults to mean what it meant.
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
} // namespace

std::string to_toml(const CaseConfig& c, const std::string& header_comment) {
  std::ostringstream s;
  std::istringstream comment(header_comment);
  for (std::string line; std::getline(comment, line);)
    s << "# " << line << "\n";
  auto num = [&](const char* k, double v) { s << k << " = " << toml_number(v) << "\n"; };
  auto str = [&](const char* k, const std::string& v) {
    s << k << " = " << toml_string(v) << "\n";
  };
  const PackingConfig& p = c.packing;
  s << "\n[packing]\n";
  str("type", p.type);
  if (p.type == "triangle") {
    s << "N = " << p.N << "\nrows = " << c.rows() << "\n";
    num("diameter", p.diameter);
  } else if (p.type == "random") {
    num("width", p.width);
    num("height", p.height);
    num("rmin", p.rmin);
    num("rmax", p.rmax);
    s << "seed = " << p.seed << "\n";
    num("fraction", p.fraction);
  } else {
    str("file", std::filesystem::absolute(p.file).string());
  }
  num("density", p.density);
  s << "\n[bonds]\n";
  if (c.bonds.target_cn)
    num("target_cn", *c.bonds.target_cn);
  else
    num("gap", c.dgap());
  num("kn", c.bonds.kn);
  num("ks_ratio", c.bonds.ks_ratio);
  num("dwr", c.bonds.dwr);
  str("shear_lever", c.bonds.shear_lever);
  str("rattlers", c.bonds.rattlers);
  str("floppy", c.bonds.floppy);
  if (c.bonds.tensile_strength) num("tensile_strength", *c.bonds.tensile_strength);
  if (c.bonds.cohesion) num("cohesion", *c.bonds.cohesion);
  num("friction_angle", c.bonds.friction_angle);
  s << "\n[contacts]\n";
  str("enabled", c.contacts.enabled);
  if (c.contacts.kn) num("kn", *c.contacts.kn);
  if (c.contacts.ks_ratio) num("ks_ratio", *c.contacts.ks_ratio);
  num("friction", c.contacts.friction);
  if (c.contacts.skin) num("skin", *c.contacts.skin);
  if (c.walls.kn) {
    s << "\n[walls]\n";
    num("kn", *c.walls.kn);
  }
  s << "\n[loads]\n";
  num("gravity", c.loads.gravity);
  s << "\n[test]\n";
  str("type", c.test.type);
  num("displacement", c.test.displacement);
  num("velocity", c.test.velocity);
  if (c.test.punch_width) num("punch_width", *c.test.punch_width);
  if (c.test.punch_center) num("punch_center", *c.test.punch_center);
  auto list = [&](const char* k, const std::vector<std::string>& v) {
    s << k << " = [";
    for (std::size_t i = 0; i < v.size(); ++i)
      s << (i ? ", " : "") << toml_string(v[i]);
    s << "]\n";
  };
  list("supports", c.test.supports);
  if (c.test.cut_depth) num("cut_depth", *c.test.cut_depth);
  num("cutter_angle", c.test.cutter_angle);
  num("cutter_speed", c.test.cutter_speed);
  if (c.test.cut_length) num("cut_length", *c.test.cut_length);
  num("max_strain", c.test.max_strain);
  num("post_peak", c.test.post_peak);
  if (c.test.platen_friction) num("platen_friction", *c.test.platen_friction);
  if (c.test.jaw_width) num("jaw_width", *c.test.jaw_width);
  s << "\n[fem]\n";
  if (c.fem.element_size) num("element_size", *c.fem.element_size);
  str("element", c.fem.element);
  str("plane", c.fem.plane);
  s << "\n[compare]\n";
  str("constants", c.compare.constants);
  if (!c.compare.lines.empty()) list("lines", c.compare.lines);
  s << "\n[solver]\n";
  str("type", c.solver.type);
  str("ordering", c.solver.ordering);
  s << "\n[explicit]\n";
  num("damping", c.explicit_.damping);
  str("start", c.explicit_.start);
  num("safety", c.explicit_.safety);
  if (c.explicit_.dt) num("dt", *c.explicit_.dt);
  num("tolerance", c.explicit_.tolerance);
  s << "max_steps = " << c.explicit_.max_steps << "\n";
  return s.str();
}

} // namespace bdem
