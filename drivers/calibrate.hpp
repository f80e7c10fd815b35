#pragma once
// Calibration (`bdem calibrate`): the bond stiffnesses (and, when needed, the contact number) that
// make a packing's UCS give a target Young's modulus and Poisson's ratio. nu depends on ks/kn and
// the geometry only, E is proportional to kn at fixed ks/kn: so ks/kn is found first, from the
// affine closed form r = (1 - 3 nu)/(1 + nu) refined by static solves (secant, kept bracketed),
// then kn by scaling. Every solve shares the packing, the bonds and the symbolic analysis.
#include <nlohmann/json.hpp>
#include <string>

#include "io/CaseFile.hpp"

namespace bdem {

struct CalibrationTarget {
  double E = 0, nu = 0;
  bool plane_strain = false;    ///< targets are E', nu' (converted through Eq. 31-32)
  std::string modulus = "eq30"; ///< E reading: eq30 (wall force over wall strain), internal, fit
  std::string poisson = "eq29"; ///< nu reading: eq29 (points A, B, C, D) or fit
  double nu_tolerance = 1e-3;   ///< |nu - target|
  double E_tolerance = 1e-3;    ///< |E / target - 1|
  double max_ks_ratio = 10;     ///< the search's upper bound on ks/kn
};

struct CalibrationResult {
  bool reached = false;
  std::string message; ///< why not, when not reached
  CaseConfig calibrated;
  double nu = 0, E = 0; ///< readings of the last solve (plane stress, or plane strain if asked)
  double affine_ks_ratio = 0, affine_kn = 0; ///< the closed-form start, r and 2E/(alpha(1-nu))
  int solves = 0;
  double seconds = 0;          ///< all of it
  double geometry_seconds = 0; ///< of which building the packing and its bonds (once)
  nlohmann::json log = nlohmann::json::array(); ///< one entry per solve
  /// A 3D DLSM case: ks/kn and kn by the closed form (Eq. 21-23, alpha = 15 / d), then one check
  /// solve of its UCS, whose readings (the 3D constants) `check` holds; nu, E are its nu_fit,
  /// E_fit.
  bool closed_form = false;
  double alpha = 0;
  nlohmann::json check;
};

/// Eq. 23 inverted: the ks/kn of the cubic lattice's affine theory for nu, (1 - 4 nu)/(1 + nu).
double dlsm_ks_ratio_for(double nu);
/// `calibrate` for a 3D DLSM case (drivers/calibrate_dlsm.cpp). CaseError for nu outside the
/// lattice's reach (ks/kn in (-2/3, 1000]: nu in [-0.995, 0.5)), E <= 0, or a 2D-only option.
CalibrationResult calibrate_dlsm(const CaseConfig& c, const CalibrationTarget& t);

/// Throws CaseError for a target no material has (nu outside (-1, 0.5] plane stress / (-1, 0.5)
/// plane strain; E <= 0); an unreachable target for this packing is a result with reached = false.
CalibrationResult calibrate(const CaseConfig& c, const CalibrationTarget& t);

} // namespace bdem
