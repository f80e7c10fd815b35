#include "io/case_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "interactions/law_registry.hpp"
#include "io/CaseKeys.hpp"

namespace bdem {
namespace {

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
    << short_number(kWallRatioMin) << ", " << short_number(kWallRatioMax)
    << "] (the wall force keeps its digits only between)";
  throw CaseError(s.str());
}

} // namespace

void check_case(CaseConfig& c, const std::string& origin) {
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
  if (c.bonds.gap && c.bonds.target_cn)
    throw CaseError(origin + ": bonds.gap and bonds.target_cn both given: the one sets the other");
  if (!c.bonds.pairs.empty()) {
    // The pairs are the network: neither Eq. 12's gap nor a contact number has a say.
    if (c.bonds.gap || c.bonds.target_cn)
      throw CaseError(origin + ": bonds.pairs and bonds." + (c.bonds.gap ? "gap" : "target_cn") +
                      " both given: the pairs are the bonds, Eq. 12 forms none");
    const std::filesystem::path f(c.bonds.pairs);
    if (f.is_relative() && origin != "--set")
      c.bonds.pairs = (std::filesystem::path(origin).parent_path() / f).string();
  }
  check_wall_stiffness(c, origin);
  // bonds.ks_ratio's range reaches below 0 for the 3D DLSM (stable to ks/kn = -2/3); the 2D
  // laws' models and theory (Eq. 1-12) are for ks >= 0.
  if (c.bonds.ks_ratio < 0 && bond_law_style(c.bonds.law).layout.dim != 3) {
    std::ostringstream s;
    s << origin << ": bonds.ks_ratio: must be >= 0 for bonds.law = \"" << c.bonds.law
      << "\" (a negative shear stiffness is for the 3D bonds.law = \"dlsm\"), got "
      << c.bonds.ks_ratio;
    throw CaseError(s.str());
  }
  // Plane strain of a 2D model is Eq. 31-32 applied to its readings; the key is the 3D UCS's.
  if (c.test.plane != "stress" &&
      !(c.packing.type == "cubic" && (c.test.type == "ucs" || c.test.type == "punch")))
    throw CaseError(origin + ": test.plane = \"" + c.test.plane +
                    "\" is for the UCS or the punch of a 3D model (test.type = \"ucs\" or "
                    "\"punch\", packing.type = \"cubic\"); a 2D model reports its plane-strain "
                    "constants by Eq. 31-32");
  // The quasi-static method breaks bonds; the other tests' static solves are linear already.
  if (c.test.method != "explicit" && c.test.type != "ucs_failure" && c.test.type != "brazilian")
    throw CaseError(origin + ": test.method = \"" + c.test.method +
                    "\" is for the strength tests (test.type = \"ucs_failure\" or "
                    "\"brazilian\"), not test.type = \"" +
                    c.test.type + "\"");
  const auto& supports = c.test.supports;
  if (std::find(supports.begin(), supports.end(), "bottom") == supports.end())
    throw CaseError(origin + ": test.supports must include \"bottom\" (the punch pushes down)");
  for (const auto& l : c.compare.lines) {
    char axis = 0;
    double v = 0;
    if (!parse_measure_line(l, axis, v))
      throw CaseError(origin + ": compare.lines: '" + l +
                      "' is not \"y=VALUE\" or \"x=VALUE\" (m)");
  }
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

} // namespace bdem
