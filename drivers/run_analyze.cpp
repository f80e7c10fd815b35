#include "drivers/run_analyze.hpp"

#include <filesystem>

#include "drivers/Ucs3dTest.hpp"
#include "drivers/build_model.hpp"
#include "drivers/loading/report.hpp"
#include "drivers/result_checks.hpp"
#include "io/Summary.hpp"
#include "model/CubicPacking.hpp"
#include "reference/HyperElastic.hpp"
#include "reference/HyperElastic3d.hpp"

namespace bdem {
namespace {

// Eq. 17 over the block's bonds, spread over its box (alpha = sum l^2 / V falls short of the
// infinite lattice's 15 / d by the surface's missing bonds), beside Eq. 20-23.
nlohmann::json analyze_3d(const CaseConfig& c, const Model& m) {
  std::vector<std::array<double, 3>> vectors(m.bonds.size());
  for (std::size_t b = 0; b < m.bonds.size(); ++b) {
    const double l = m.bonds.length[b];
    vectors[b] = {l * m.bonds.nx[b], l * m.bonds.ny[b], l * m.bonds.nz[b]};
  }
  const Box3 box = sphere_bounds(m.particles);
  const double volume = box.extent(0) * box.extent(1) * box.extent(2);
  const double kn = c.bonds.kn, r = c.bonds.ks_ratio;
  const AffineElasticity3d a = affine_elasticity_3d(vectors, kn, r * kn, volume);
  nlohmann::json j;
  j["case"] = c.name;
  j["dimension"] = 3;
  j["particles"] = m.particles.size();
  j["bonds"] = m.bonds.size();
  j["CN"] = contact_number(m.particles.size(), m.bonds.size());
  j["volume"] = volume;
  j["alpha"] = a.alpha;
  j["C"] = nlohmann::json::array();
  for (int row = 0; row < 6; ++row) {
    j["C"].push_back(nlohmann::json::array());
    for (int col = 0; col < 6; ++col)
      j["C"][row].push_back(a.C(row, col));
  }
  j["isotropic"] = {{"bulk", a.bulk}, {"shear", a.shear}, {"E", a.E}, {"nu", a.nu}};
  j["anisotropy"] = a.anisotropy;
  const double lattice_alpha = CubicPacking{1, 1, 1, c.packing.diameter}.alpha();
  j["closed_form"] = {{"nu", affine_nu_3d(r)},
                      {"E", affine_E_3d(a.alpha, kn, r)},
                      {"lattice_alpha", lattice_alpha},
                      {"lattice_E", affine_E_3d(lattice_alpha, kn, r)}};
  return j;
}

} // namespace

std::string analyze_3d_report(const CaseConfig& c, const nlohmann::json& j) {
  std::string t = printf_string(
      "case %s: 3D, %zu particles, %zu bonds (CN %.4f), alpha = sum l^2 / volume = %.6g\n",
      c.name.c_str(), j["particles"].get<std::size_t>(), j["bonds"].get<std::size_t>(),
      j["CN"].get<double>(), j["alpha"].get<double>());
  t += "  affine elasticity (Eq. 17, Voigt xx yy zz xy yz xz, engineering shears), Pa:\n";
  for (const auto& row : j["C"]) {
    t += "   ";
    for (const auto& v : row)
      t += printf_string(" %13.6e", v.get<double>());
    t += "\n";
  }
  const auto& iso = j["isotropic"];
  const auto& cf = j["closed_form"];
  t += printf_string("  anisotropy ||C - C_iso|| / ||C|| = %.3e\n", j["anisotropy"].get<double>());
  t += "                   isotropic part   closed form (r = ks/kn)\n";
  t += printf_string("  nu               %-16.6f %-16.6f (1 - r)/(4 + r), Eq. 23\n",
                     iso["nu"].get<double>(), cf["nu"].get<double>());
  t += printf_string("  E                %-16.6e %-16.6e alpha kn (2 + 3 r)/(3 (4 + r)), Eq. 21\n",
                     iso["E"].get<double>(), cf["E"].get<double>());
  t += printf_string("  the infinite lattice: alpha = 15/d = %.6g, E = %.6e Pa (Eq. 20-21)\n",
                     cf["lattice_alpha"].get<double>(), cf["lattice_E"].get<double>());
  return t;
}

nlohmann::json run_analyze_case(const CaseConfig& c, const std::string& out_dir) {
  if (case_dimension(c) == 3) {
    if (c.packing.type != "cubic")
      throw CaseError(c.file + ": bdem analyze of a 3D model compares with the cubic lattice's "
                               "affine theory: it takes packing.type = \"cubic\"");
    nlohmann::json j = analyze_3d(c, build_model(c));
    require_finite(j);
    if (!out_dir.empty())
      write_json_atomic((std::filesystem::path(out_dir) / "analysis.json").string(), j);
    return j;
  }
  const Model m = build_model(c);
  const Bounds box = disk_bounds(m.particles);
  const AffineElasticity a = affine_elasticity(m, box.width() * box.height());
  const double r = c.bonds.ks_ratio;
  nlohmann::json j;
  j["case"] = c.name;
  j["particles"] = m.particles.size();
  j["bonds"] = m.bonds.size();
  j["CN"] = contact_number(m.particles.size(), m.bonds.size());
  j["area"] = a.area;
  j["alpha"] = a.alpha;
  j["C"] = {{a.C(0, 0), a.C(0, 1), a.C(0, 2)},
            {a.C(1, 0), a.C(1, 1), a.C(1, 2)},
            {a.C(2, 0), a.C(2, 1), a.C(2, 2)}};
  j["isotropic"] = {{"bulk", a.bulk},
                    {"shear", a.shear},
                    {"E", a.E},
                    {"nu", a.nu},
                    {"E_plane_strain", a.E_plane_strain},
                    {"nu_plane_strain", a.nu_plane_strain}};
  j["anisotropy"] = a.anisotropy;
  j["closed_form"] = {{"nu", affine_nu_2d(r)},
                      {"E", affine_E_2d(a.alpha, c.bonds.kn, r)},
                      {"nu_plane_strain", affine_nu_2d(r) / (1 + affine_nu_2d(r))},
                      {"nu_3d_eq23", affine_nu_3d(r)}};
  require_finite(j);
  if (!out_dir.empty())
    write_json_atomic((std::filesystem::path(out_dir) / "analysis.json").string(), j);
  return j;
}

} // namespace bdem
