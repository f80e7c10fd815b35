// `bdem calibrate` on a 3D DLSM case (the cubic lattice): the closed form of the lattice's affine
// theory, then one static check of the case's UCS (drivers/run_ucs3d).
#include <cmath>
#include <cstdio>

#include "drivers/calibrate.hpp"
#include "drivers/run_ucs3d.hpp"
#include "drivers/wall_clock.hpp"
#include "model/CubicPacking.hpp"
#include "reference/HyperElastic.hpp"
#include "reference/HyperElastic3d.hpp"

namespace bdem {

double dlsm_ks_ratio_for(double nu) {
  return (1 - 4 * nu) / (1 + nu);
}

CalibrationResult calibrate_dlsm(const CaseConfig& c0, const CalibrationTarget& t) {
  const auto t0 = Clock::now();
  if (t.plane_strain)
    throw CaseError("calibrate: --plane strain is for a 2D model's targets (E', nu' through Eq. "
                    "31-32); a 3D DLSM case's targets are its 3D constants, and its test.plane "
                    "sets the check solve's conditions");
  if (t.modulus != "eq30" || t.poisson != "eq29")
    throw CaseError("calibrate: --modulus and --poisson choose the 2D search's readings; a 3D DLSM "
                    "case is calibrated by the closed form (Eq. 21-23) and its check solve reports "
                    "every reading");
  // Eq. 23 inverted. nu falls strictly with r (dnu/dr = -5 / (4 + r)^2); the lattice takes
  // ks/kn in (-2/3, 1000] (bonds.ks_ratio), where the affine tensor is positive definite.
  constexpr double r_max = 1000;
  const double nu_min = affine_nu_3d(r_max), r = dlsm_ks_ratio_for(t.nu);
  if (!(t.nu < 0.5 && t.nu >= nu_min)) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "calibrate: --nu %.6g is out of the DLSM's reach: Eq. 23 inverted gives ks/kn = "
                  "(1 - 4 nu)/(1 + nu) = %.6g, and the cubic lattice is stable (and bonds.ks_ratio "
                  "is taken) for ks/kn in (-2/3, %g] only, i.e. nu in [%.6f, 0.5)",
                  t.nu, r, r_max, nu_min);
    throw CaseError(buf);
  }
  if (!(t.E > 0) || !std::isfinite(t.E))
    throw CaseError("calibrate: --E must be a positive modulus (Pa)");
  // The infinite lattice's alpha = 15 / d, not the block's: every interior site of any block is
  // the infinite lattice's (its 18 bonds, Eq. 20 exactly), so kn and ks so found are the
  // material's, whatever the block, and the block's readings converge to the target as its size
  // grows. The block's own sum l^2 / V is lower by the surface's missing bonds and changes with
  // its size; a kn from it would match only the averaged stiffness of this one block.
  const double alpha = CubicPacking{1, 1, 1, c0.packing.diameter}.alpha();
  const double kn = 3 * t.E * (4 + r) / (alpha * (2 + 3 * r)); // Eq. 21 solved for kn

  CalibrationResult out;
  out.reached = true;
  out.closed_form = true;
  out.alpha = alpha;
  out.affine_ks_ratio = r;
  out.affine_kn = kn;
  CaseConfig c = c0;
  c.bonds.ks_ratio = r;
  c.bonds.kn = kn;
  out.calibrated = c;
  // The check: the case's UCS with those constants (a free block below ks/kn of about -0.53 to
  // -0.57 is not stable: the solve refuses it, naming this block's limit).
  const nlohmann::json j = run_ucs3d_static(c, "");
  out.solves = 1;
  const auto& mat = j["material"]; // the 3D constants (Eq. 31-32 applied in plane strain)
  out.nu = mat["nu_fit"].get<double>();
  out.E = mat["E_fit"].get<double>();
  out.check = {{"plane", c.test.plane},
               {"particles", j["particles"]},
               {"nu", mat["nu"]},
               {"nu_fit", mat["nu_fit"]},
               {"E", mat["E"]},
               {"E_fit", mat["E_fit"]},
               {"nu_fit_minus_target", out.nu - t.nu},
               {"E_fit_over_target", out.E / t.E},
               {"readings",
                {{"nu", j["nu"]}, {"nu_fit", j["nu_fit"]}, {"E", j["E"]}, {"E_fit", j["E_fit"]}}},
               {"affine_theory", j["affine_theory"]}};
  out.log.push_back({{"ks_ratio", r}, {"kn", kn}, {"nu", out.nu}, {"E", out.E}});
  out.seconds = since(t0);
  out.geometry_seconds =
      j["seconds"]["packing"].get<double>() + j["seconds"]["bonds"].get<double>();
  return out;
}

} // namespace bdem
