#pragma once
// The 3D distinct lattice spring model (DLSM; Sec. 2.3, Eq. 24-28; Zhao, Fang & Zhao 2011),
// bonds.law = "dlsm": points with ux, uy, uz (DofLayout::point3d), each bond a normal spring kn
// along its reference normal n and a multi-body shear spring ks driven by the local strain.
//
// Local strain of particle p (the "least square method over the displacements of a cloud of
// particles linked to the particle"): the displacement gradient G_p that minimises
//   sum over p's bonded neighbours q of |(u_q - u_p) - G_p (x_q - x_p)|^2,
// i.e. G_p = [sum_q (u_q - u_p) (x_q - x_p)^T] A_p^-1 with A_p = sum_q (x_q - x_p)(x_q - x_p)^T,
// and [eps]_p = sym(G_p). The full gradient is fitted and then symmetrised, rather than a
// symmetric eps fitted directly, because only the former is objective everywhere: for u = H x
// (any H) the fit returns G_p = H exactly at every particle whose neighbours span 3D, so a
// uniform strain is reproduced and a (small-strain) rigid rotation gives zero strain, at faces,
// edges and corners too. A direct symmetric fit mixes the rotation into the strain wherever A_p
// is not isotropic (every surface particle).
//
// Bond (i, j), length l: [eps]_bond = ([eps]_i + [eps]_j) / 2 (Eq. 26), shear displacement
// u_s = l (I - n n^T) [eps]_bond n (Eq. 27), normal displacement u_n = (u_j - u_i) . n (Eq. 25).
// Eq. 28 has two readings (BondLawParams::dlsm_shear, docs/dlsm.md):
// - energy (the default): the bond holds 1/2 kn u_n^2 + 1/2 ks |u_s|^2; u_s is linear in the
//   displacements of the union of i's and j's clouds, so the bond's forces are the gradient of
//   that energy (spread over both clouds, B^T D B) and the stiffness is symmetric;
// - pair (Eq. 28 literally): the shear force F_s = ks u_s acts on the bond's two particles only,
//   +F_s on j and -F_s on i (and kn u_n n as before). Its tangent has non-zero rows at i and j
//   only but columns over the whole tuple (u_s reads both clouds): N^T D B, N = [-I at i, +I at
//   j], not symmetric, and the action is the gradient of no energy. The pair carries no moment,
//   so the couple l n x F_s of each bond is unbalanced: rigid motions still move no force (B
//   annihilates them), but the forces' moment about a point is not zero.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "interactions/Interaction.hpp"
#include "model/Model.hpp"

namespace bdem {

/// The bond layers of ghosts a rank's part of a DLSM model needs around its owned particles
/// (partition/ cut_part_layers) for its rows and its action to be complete there. Bond (a, b)'s
/// tuple is a's and b's clouds (each particle with its bonded neighbours), so an owned particle p
/// is in it when a or b is p or bonded to p: those bonds' ends lie within 2 bonds of p, and their
/// clouds' particles within 3. So K's row of p couples p to particles up to 3 bonds away (K_pq of
/// p and q at distance 3 is B_p^T D B_q of the bond between p's neighbour a and q's neighbour b),
/// and the action's force on p reads displacements up to 3 bonds away; the clouds of the
/// particles within 2 bonds must be whole, which a part with 3 layers and every bond between its
/// particles has. tests/test_dlsm_parts.cpp checks that 3 layers give the whole model's rows and
/// action on the owned particles, and 2 do not.
constexpr int dlsm_halo_layers = 3;

/// The model's bonds under the DLSM, the reading of Eq. 28 the law's dlsm_shear names. Tuple k is
/// bond k with the particles of both its ends' clouds: every particle bonded to i or to j, and i
/// and j, in increasing id. The model is read, not copied: build it after the model's bonds.
class DlsmBonds final : public BondInteraction {
public:
  /// std::invalid_argument unless the model is 3D (layout point3d, particles with z, bonds with
  /// nz) and every particle's bonded neighbours span 3D (the least squares need it), and, on a
  /// rank's part, unless it holds dlsm_halo_layers layers of ghosts.
  explicit DlsmBonds(const Model& m);

  std::string style() const override { return "dlsm"; }
  const DofLayout& layout() const override { return layout_; }
  std::size_t size() const override { return m_.bonds.size(); }
  int max_arity() const override { return max_arity_; }
  int particles(std::size_t k, std::int32_t* ids) const override;
  /// The gradient of add_internal_force: B^T D B (energy), N^T D B (pair; rows of particles other
  /// than i and j are zero).
  void tangent(std::size_t k, double* K) const override;
  /// False for the pair reading with ks != 0.
  bool symmetric() const override { return !pair_ || ks_ == 0; }
  void add_internal_force(std::size_t k, const double* u, double* r) const override;
  /// 1/2 kn u_n^2 + 1/2 ks |u_s|^2, what the springs hold, in both readings (in the pair reading
  /// the action is not its gradient).
  double energy(std::size_t k, const double* u) const override;
  /// kn u_n (tension positive), ks |u_s| (a magnitude: the shear force is a vector normal to the
  /// bond) and no moment.
  BondForce force(std::size_t k, const double* u) const override;

  /// Particle p's local strain [eps]_p at displacements u (a full vector), row-major 3 x 3.
  void local_strain(std::size_t p, const double* u, double eps[9]) const;
  /// Bond k's shear displacement u_s (Eq. 27) at u.
  void shear_displacement(std::size_t k, const double* u, double us[3]) const;
  /// Bond k's normal displacement u_n = (u_j - u_i) . n (Eq. 25) at u.
  double normal_displacement(std::size_t k, const double* u) const;

  /// Particle p's cloud, itself included: entries cloud_begin(p) .. cloud_end(p) - 1, each a
  /// particle id and its weight w (3 values), G_p = sum over the entries of u_id w^T (for the
  /// explicit DLSM's particle passes, interactions/dlsm_dynamics).
  long cloud_begin(std::size_t p) const { return cloud_ptr_[p]; }
  long cloud_end(std::size_t p) const { return cloud_ptr_[p + 1]; }
  std::int32_t cloud_id(long e) const { return cloud_id_[static_cast<std::size_t>(e)]; }
  const double* cloud_weight(long e) const { return &cloud_w_[3 * static_cast<std::size_t>(e)]; }
  double kn() const { return kn_; }
  double ks() const { return ks_; }

private:
  /// Bond k as a linear map of its tuple's displacements: for each particle of the tuple its id,
  /// the 3 x 3 block of u_s (row-major) and the 3 coefficients of u_n.
  struct BondMap {
    std::vector<std::int32_t> ids;
    std::vector<double> shear;  ///< 9 per particle
    std::vector<double> normal; ///< 3 per particle
  };
  void bond_map(std::size_t k, BondMap& b) const;

  const Model& m_;
  DofLayout layout_;
  double kn_, ks_;
  bool pair_; ///< DlsmShear::Pair
  /// Each particle's cloud, itself included, in increasing id: G_p = sum_q u_q w_pq^T over the
  /// entries cloud_ptr_[p] .. cloud_ptr_[p + 1] - 1 (w_pq = A_p^-1 (x_q - x_p), and minus their
  /// sum for q = p).
  std::vector<long> cloud_ptr_;
  std::vector<std::int32_t> cloud_id_;
  std::vector<double> cloud_w_; ///< 3 per entry
  int max_arity_ = 0;
};

} // namespace bdem
