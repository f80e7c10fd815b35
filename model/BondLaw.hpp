#pragma once
// The bond law of Sec. 2.1, in one place for both solvers. A bond's deformation is a linear map B
// of the six DOFs (ux, uy, theta of i, then of j), its forces are D times that deformation, and its
// nodal forces are B^T times the forces. The implicit solver assembles K = B^T D B; the explicit
// solver applies B to velocities * dt (Eq. 3-11) and B^T to the integrated forces. One B, so the
// static answer and the dynamic one are answers to the same model.
#include <Eigen/Core>

#include <cmath>

namespace bdem {

/// Lever arms of the shear spring's rotation terms in Eq. 11.
enum class ShearLever {
  MidGap, ///< Ri + g/2, Rj + g/2: contact point mid-gap; a rigid rotation of the pair gives no
          ///< shear
  Radius, ///< Ri, Rj: Eq. 11 literally; a rigid rotation gives shear = gap * rotation
};

struct BondLawParams {
  double kn = 1e9; ///< normal stiffness (N/m per unit thickness), split into two kn/2 sub-springs
  double ks = 0;   ///< shear stiffness, ks = r * kn
  double dwr = 0;  ///< Eq. 1: sub-spring spacing d_b = dwr * min(Ri, Rj)
  ShearLever lever = ShearLever::MidGap;
  // Strength (explicit runs; the static solve is linear elastic). Stresses on a sub-spring's
  // share of the bond's width (see breaks()); infinite: the bond never breaks.
  double tensile_strength = INFINITY; ///< sigma_t (Pa)
  double cohesion = INFINITY;         ///< c (Pa)
  double friction_angle = 0;          ///< phi (radians)
  bool breakable() const { return tensile_strength < INFINITY || cohesion < INFINITY; }
};

/// How a bond failed.
enum class BondBreak { none, tension, shear };

/// What the law needs to know about one bond's geometry.
struct BondFrame {
  double nx, ny; ///< unit normal i -> j (Eq. 7-8); the tangent is t = (-ny, nx)
  double li, lj; ///< shear lever arms
  double db;     ///< sub-spring spacing (Eq. 1)
};

/// Relative displacement measures (or their rates, when fed velocities).
struct BondStrain {
  double normal;   ///< (uj - ui) . n, extension positive (Eq. 6)
  double shear;    ///< (uj - ui) . t - li*theta_i - lj*theta_j (Eq. 11)
  double rotation; ///< theta_j - theta_i (Eq. 2)
};

/// Bond forces: normal (tension positive), shear, and moment carried by the sub-spring pair.
struct BondForce {
  double normal, shear, moment;
};

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

class BondLaw {
public:
  explicit BondLaw(const BondLawParams& p) : p_(p), tan_phi_(std::tan(p.friction_angle)) {}
  const BondLawParams& params() const { return p_; }

  BondFrame frame(double nx, double ny, double ri, double rj, double gap) const {
    BondFrame f{nx, ny, ri, rj, p_.dwr * (ri < rj ? ri : rj)};
    if (p_.lever == ShearLever::MidGap) {
      f.li += 0.5 * gap;
      f.lj += 0.5 * gap;
    }
    return f;
  }

  /// Rows of B: d(normal, shear, rotation)/d(ux_i, uy_i, th_i, ux_j, uy_j, th_j).
  static Eigen::Matrix<double, 3, 6> kinematics(const BondFrame& f);
  static BondStrain strain(const BondFrame& f, const double qi[3], const double qj[3]) {
    const double dx = qj[0] - qi[0], dy = qj[1] - qi[1];
    return {dx * f.nx + dy * f.ny, -dx * f.ny + dy * f.nx - f.li * qi[2] - f.lj * qj[2],
            qj[2] - qi[2]};
  }

  /// Eq. 4, 5, 10: normal kn, shear ks, bending kn*d_b^2/4 (two kn/2 sub-springs at +-d_b/2).
  BondForce force(const BondFrame& f, const BondStrain& s) const {
    return {p_.kn * s.normal, p_.ks * s.shear, bending_stiffness(f) * s.rotation};
  }
  double bending_stiffness(const BondFrame& f) const { return 0.25 * p_.kn * f.db * f.db; }

  /// Forces of the two sub-springs (Eq. 9 integrated): normal/2 +- moment/d_b.
  static void sub_spring_forces(const BondFrame& f, const BondForce& F, double& plus,
                                double& minus);

  /// The modified Mohr-Coulomb criterion (Mohr-Coulomb with a tension cut-off) on each
  /// sub-spring (docs/breakage.md): a bond of width w = 2 min(Ri, Rj) (per unit thickness) gives
  /// each sub-spring w/2, so sigma = F_sub / (w/2) (tension positive) and both carry half the
  /// shear force, tau = |F_shear| / w. A sub-spring fails in tension when sigma >= sigma_t, in
  /// shear when tau >= c - sigma tan(phi); the bond breaks when either sub-spring fails.
  /// Inline: the explicit solver asks it of every bond every step.
  BondBreak breaks(const BondFrame& f, const BondForce& F, double width) const {
    const double m = f.db > 0 ? F.moment / f.db : 0.0;
    const double to_sigma = 2 / width, tau = std::abs(F.shear) / width;
    for (const double sub : {0.5 * F.normal + m, 0.5 * F.normal - m}) {
      const double sigma = sub * to_sigma;
      if (sigma >= p_.tensile_strength) return BondBreak::tension;
      if (tau >= p_.cohesion - sigma * tan_phi_) return BondBreak::shear;
    }
    return BondBreak::none;
  }

  /// B^T F: the generalised forces the bond exerts *against* the DOFs (internal force vector); the
  /// force acting on the particles is its negative.
  static void internal_forces(const BondFrame& f, const BondForce& F, double gi[3], double gj[3]) {
    const double fx = F.normal * f.nx - F.shear * f.ny; // along n and t, acting on j's DOFs
    const double fy = F.normal * f.ny + F.shear * f.nx;
    gi[0] = -fx;
    gi[1] = -fy;
    gi[2] = -f.li * F.shear - F.moment;
    gj[0] = fx;
    gj[1] = fy;
    gj[2] = -f.lj * F.shear + F.moment;
  }

  /// K_b = B^T D B (symmetric, positive semi-definite, rank 3 when kn, ks and d_b are non-zero).
  Matrix6 stiffness(const BondFrame& f) const;

private:
  BondLawParams p_;
  double tan_phi_; // of the friction angle, once: breaks() runs for every bond every step
};

} // namespace bdem
