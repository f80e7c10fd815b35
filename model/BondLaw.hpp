#pragma once
// A bond law's data, as the model holds it: the parameters a case file gives (which law, its
// stiffnesses and strengths) and what the laws report per bond (forces, how a bond broke). The
// laws themselves (their kinematics, forces, stiffness, energy and failure) are interactions:
// interactions/bonded_disk.hpp, interactions/central.hpp, registered by name in
// interactions/law_registry.hpp.
#include <cmath>
#include <string>

namespace bdem {

/// Lever arms of the shear spring's rotation terms in Eq. 11.
enum class ShearLever {
  MidGap, ///< Ri + g/2, Rj + g/2: contact point mid-gap; a rigid rotation of the pair gives no
          ///< shear
  Radius, ///< Ri, Rj: Eq. 11 literally; a rigid rotation gives shear = gap * rotation
};

/// Which reading of the DLSM's Eq. 28 (bonds.law = "dlsm", docs/dlsm.md) the shear spring takes.
enum class DlsmShear {
  Energy, ///< the bond holds 1/2 ks |u_s|^2 and its forces are that energy's gradient (spread
          ///< over both clouds): a symmetric K
  Pair,   ///< Eq. 28 literally: ks u_s acts on the bond's two particles only (+ on j, - on i):
          ///< a non-symmetric K
};

struct BondLawParams {
  std::string name = "bonded_disk"; ///< the registered law (bonds.law)
  double kn = 1e9; ///< normal stiffness (N/m per unit thickness), split into two kn/2 sub-springs
  double ks = 0;   ///< shear stiffness, ks = r * kn
  double dwr = 0;  ///< Eq. 1: sub-spring spacing d_b = dwr * min(Ri, Rj)
  ShearLever lever = ShearLever::MidGap;
  DlsmShear dlsm_shear = DlsmShear::Energy; ///< the DLSM's reading of Eq. 28 (no other law's)
  // Strength (explicit runs; the static solve is linear elastic). Stresses on a sub-spring's
  // share of the bond's width (BondedDiskLaw::breaks); infinite: the bond never breaks.
  double tensile_strength = INFINITY; ///< sigma_t (Pa)
  double cohesion = INFINITY;         ///< c (Pa)
  double friction_angle = 0;          ///< phi (radians)
  bool breakable() const { return tensile_strength < INFINITY || cohesion < INFINITY; }
};

/// How a bond failed.
enum class BondBreak { none, tension, shear };

/// Bond forces: normal (tension positive), shear, and moment carried by the sub-spring pair (a
/// law without shear or bending leaves those 0).
struct BondForce {
  double normal, shear, moment;
};

} // namespace bdem
