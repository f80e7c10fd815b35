#pragma once
// The bonded-disk law of Sec. 2.1, in one place for both solvers. A bond's deformation is a linear
// map B of the six DOFs (ux, uy, theta of i, then of j), its forces are D times that deformation,
// and its nodal forces are B^T times the forces. B is written once, as strain() (B q) and its
// adjoint internal_forces() (B^T F); kinematics() builds the matrix from strain() and stiffness()
// is B^T D B from it. The implicit solver assembles the stiffness; the explicit solver applies B
// to velocities * dt (Eq. 3-11) and B^T to the integrated forces. One B, so the static answer and
// the dynamic one are answers to the same model.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "interactions/Interaction.hpp"
#include "interactions/pair_bonds.hpp"
#include "model/BondLaw.hpp"
#include "model/Model.hpp"

namespace bdem {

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

/// A bond's elastic energy by spring: F . D^-1 F / 2 split into its three terms.
struct BondEnergy {
  double normal, shear, bending;
  double total() const { return normal + shear + bending; }
};

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

class BondedDiskLaw {
public:
  explicit BondedDiskLaw(const BondLawParams& p) : p_(p), tan_phi_(std::tan(p.friction_angle)) {}
  const BondLawParams& params() const { return p_; }

  BondFrame frame(double nx, double ny, double ri, double rj, double gap) const {
    BondFrame f{nx, ny, ri, rj, p_.dwr * (ri < rj ? ri : rj)};
    if (p_.lever == ShearLever::MidGap) {
      f.li += 0.5 * gap;
      f.lj += 0.5 * gap;
    }
    return f;
  }
  /// Bond b of model m in its reference configuration.
  BondFrame frame(const Model& m, std::size_t b) const {
    return frame(m.bonds.nx[b], m.bonds.ny[b], m.particles.radius[m.bonds.i[b]],
                 m.particles.radius[m.bonds.j[b]], m.bonds.gap[b]);
  }

  /// B q: the deformation of the bond under DOFs qi, qj (ux, uy, theta of each).
  static BondStrain strain(const BondFrame& f, const double qi[3], const double qj[3]) {
    const double dx = qj[0] - qi[0], dy = qj[1] - qi[1];
    return {dx * f.nx + dy * f.ny, -dx * f.ny + dy * f.nx - f.li * qi[2] - f.lj * qj[2],
            qj[2] - qi[2]};
  }
  /// B^T F: the generalised forces the bond exerts *against* the DOFs (internal force vector);
  /// the force acting on the particles is its negative. The adjoint of strain(), term by term.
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
  /// The matrix B, rows d(normal, shear, rotation)/d(ux_i, uy_i, th_i, ux_j, uy_j, th_j): column k
  /// is strain() of the unit displacement of DOF k.
  static Eigen::Matrix<double, 3, 6> kinematics(const BondFrame& f);

  /// Eq. 4, 5, 10: normal kn, shear ks, bending kn*d_b^2/4 (two kn/2 sub-springs at +-d_b/2).
  BondForce force(const BondFrame& f, const BondStrain& s) const {
    return {p_.kn * s.normal, p_.ks * s.shear, bending_stiffness(f) * s.rotation};
  }
  double bending_stiffness(const BondFrame& f) const { return 0.25 * p_.kn * f.db * f.db; }
  /// K_b = B^T D B (symmetric, positive semi-definite, rank 3 when kn, ks and d_b are non-zero).
  Matrix6 stiffness(const BondFrame& f) const;

  /// The elastic energy of a bond carrying F, F . D^-1 F / 2, by spring; a spring without
  /// stiffness carries no force and holds no energy. Inline: the explicit solver's energy books
  /// ask it of every bond every step.
  BondEnergy energy_parts(const BondFrame& f, const BondForce& F) const {
    const double kn = p_.kn, ks = p_.ks, db = f.db;
    return {kn > 0 ? 0.5 * F.normal * F.normal / kn : 0.0,
            ks > 0 ? 0.5 * F.shear * F.shear / ks : 0.0,
            db > 0 ? 2 * F.moment * F.moment / (kn * db * db) : 0.0};
  }
  double energy(const BondFrame& f, const BondForce& F) const { return energy_parts(f, F).total(); }

  /// Forces of the two sub-springs (Eq. 9 integrated): normal/2 +- moment/d_b.
  static void sub_spring_forces(const BondFrame& f, const BondForce& F, double& plus,
                                double& minus) {
    const double m = f.db > 0 ? F.moment / f.db : 0.0;
    plus = 0.5 * F.normal + m;
    minus = 0.5 * F.normal - m;
  }

  /// The modified Mohr-Coulomb criterion (Mohr-Coulomb with a tension cut-off) on each
  /// sub-spring (docs/breakage.md): a bond of width w = 2 min(Ri, Rj) (per unit thickness) gives
  /// each sub-spring w/2, so sigma = F_sub / (w/2) (tension positive) and both carry half the
  /// shear force, tau = |F_shear| / w. A sub-spring fails in tension when sigma >= sigma_t, in
  /// shear when tau >= c - sigma tan(phi); the bond breaks when either sub-spring fails.
  /// Inline: the explicit solver asks it of every bond every step.
  BondBreak breaks(const BondFrame& f, const BondForce& F, double width) const {
    double plus, minus;
    sub_spring_forces(f, F, plus, minus);
    const double to_sigma = 2 / width, tau = std::abs(F.shear) / width;
    for (const double sub : {plus, minus}) {
      const double sigma = sub * to_sigma;
      if (sigma >= p_.tensile_strength) return BondBreak::tension;
      if (tau >= p_.cohesion - sigma * tan_phi_) return BondBreak::shear;
    }
    return BondBreak::none;
  }

  /// The smallest load factor lambda >= 0 at which the bond carrying lambda F meets breaks()'s
  /// criterion, and how it breaks there (a tension cut-off met at the same lambda as the
  /// Mohr-Coulomb line wins, as in breaks()); INFINITY and none when it never does. Each
  /// sub-spring's sigma and tau grow in proportion to lambda, so the cut-off lambda sigma >=
  /// sigma_t is met at sigma_t / sigma (sigma > 0) and the line lambda tau >= c - lambda sigma
  /// tan(phi) at c / (tau + sigma tan(phi)) (when that is positive). The quasi-static strength
  /// tests (statics/SequentiallyLinear.hpp) break their bonds where this says.
  struct Critical {
    double lambda = INFINITY;
    BondBreak kind = BondBreak::none;
  };
  Critical critical_load_factor(const BondFrame& f, const BondForce& F, double width) const {
    double plus, minus;
    sub_spring_forces(f, F, plus, minus);
    const double to_sigma = 2 / width, tau = std::abs(F.shear) / width;
    Critical at;
    for (const double sub : {plus, minus}) {
      const double sigma = sub * to_sigma;
      if (sigma > 0 && p_.tensile_strength < INFINITY) {
        const double l = std::max(0.0, p_.tensile_strength) / sigma;
        if (l < at.lambda) at = {l, BondBreak::tension};
      }
      const double grows = tau + sigma * tan_phi_;
      if (grows > 0 && p_.cohesion < INFINITY) {
        const double l = std::max(0.0, p_.cohesion) / grows;
        if (l < at.lambda) at = {l, BondBreak::shear};
      }
    }
    return at;
  }

private:
  BondLawParams p_;
  double tan_phi_; // of the friction angle, once: breaks() runs for every bond every step
};

/// A model's bonds under the bonded-disk law, as an interaction: tuple k is bond k, (i, j), on
/// the disks' (ux, uy, theta). The model is read, not copied: build it after the model's bonds.
class BondedDiskBonds : public PairBonds {
public:
  explicit BondedDiskBonds(const Model& m) : PairBonds(m, DofLayout::disk2d()), law_(m.law) {}
  const BondedDiskLaw& law() const { return law_; }

  std::string style() const override { return "bonded_disk"; }
  void tangent(std::size_t k, double* K) const override;
  void add_internal_force(std::size_t k, const double* u, double* r) const override;
  double energy(std::size_t k, const double* u) const override;
  BondForce force(std::size_t k, const double* u) const override;

private:
  BondedDiskLaw law_;
};

} // namespace bdem
