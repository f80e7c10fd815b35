#include "drivers/run_analyze.hpp"

#include <filesystem>

#include "drivers/build_model.hpp"
#include "drivers/result_checks.hpp"
#include "io/Summary.hpp"
#include "reference/HyperElastic.hpp"

namespace bdem {

nlohmann::json run_analyze_case(const CaseConfig& c, const std::string& out_dir) {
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
