#pragma once
// Hyper-elastic (affine) analysis of a 3D bond network (Sec. 2.2, Eq. 13-23): every particle
// follows a uniform strain exactly, each bond of length l and direction xi stores
// kn l^2 (xi.eps.xi)^2 / 2 in its normal spring (Eq. 13) and ks |eps.xi l - (xi.eps.xi) xi l|^2 / 2
// in its shear spring (Eq. 14-15), and the elasticity tensor is the second derivative of the
// energy per volume (Eq. 17):
//   c_ijnm = (1/V) sum_bonds l^2 (kn xi_i xi_j xi_n xi_m + ks (delta_in xi_j xi_m - xi_i xi_j xi_n
//   xi_m)).
// That c is not symmetric in i, j (the shear term); only the symmetric strain does work, so the
// Voigt matrix here is the energy's quadratic form in the symmetric strain (xx, yy, zz, xy, yz,
// xz, engineering shear strains gamma = 2 eps): C(r, s) averages c over both index pairs (Eq. 19
// averages the second). For bonds spread evenly over directions it is Eq. 20, whose second
// diagonal entry reads 3 kn + ks in the paper: isotropy makes it 3 kn + 2 ks like the first and
// third (tested). The model's own DOFs (rotations, the DLSM's local strain) do not enter: this is
// the theory the lattice is compared with, not the lattice.
#include <Eigen/Core>

#include <array>
#include <vector>

namespace bdem {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct AffineElasticity3d {
  Matrix6d C;        ///< Voigt matrix (Pa): xx, yy, zz, xy, yz, xz (engineering shear)
  double volume = 0; ///< the volume the bonds are spread over (m^3)
  double alpha = 0;  ///< alpha^3D = sum l^2 / V (Eq. 21)
  // The isotropic part, C averaged over all orientations (Voigt's average), depends on alpha
  // alone: K = alpha kn / 9 and G = alpha (2 kn + 3 ks) / 30, so its nu is Eq. 23 for bonds in
  // any directions; how far C is from it is what the packing decides.
  double bulk = 0;       ///< isotropic part: K = (C_iijj summed) / 9
  double shear = 0;      ///< isotropic part: (sum C_ii - sum C_ij + 3 sum C_44..66) / 15
  double E = 0, nu = 0;  ///< of the isotropic part
  double anisotropy = 0; ///< ||C - C_iso||_F / ||C||_F: 0 for bonds spread evenly enough
};

/// The affine elasticity of bonds given as vectors l xi (each bond once, in either direction)
/// with springs kn, ks, spread over `volume`.
AffineElasticity3d affine_elasticity_3d(const std::vector<std::array<double, 3>>& bonds, double kn,
                                        double ks, double volume);

/// Eq. 20-23 in closed form, r = ks/kn: nu = (1 - r)/(4 + r) (affine_nu_3d, HyperElastic.hpp),
/// E = alpha kn (2 + 3 r) / (3 (4 + r)) (Eq. 21 solved for E).
double affine_E_3d(double alpha, double kn, double r);

/// The springs that give an isotropic 3D network of alpha^3D the moduli E and nu (Eq. 21-22):
/// kn = 3 E / (alpha (1 - 2 nu)), ks = 3 (1 - 4 nu) E / (alpha (1 + nu)(1 - 2 nu)). nu in
/// (-1, 0.5); ks < 0 above nu = 1/4.
struct SpringPair {
  double kn, ks;
};
SpringPair springs_for_3d(double alpha, double E, double nu);

} // namespace bdem
