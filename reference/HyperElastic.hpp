#pragma once
// Hyper-elastic (affine) analysis of a bond network (Sec. 2.2): the elasticity tensor of the
// packing's actual bonds under a uniform strain, the 2D form of Eq. 17,
//   c_ijnm = (1/A) sum_bonds l^2 (kn xi_i xi_j xi_n xi_m + ks (delta_in xi_j xi_m - xi_i xi_j xi_n
//   xi_m)),
// in the Voigt form of Eq. 19 (xx, yy, xy with engineering shear strain), its isotropic part and
// how far the packing is from it. No relaxation: particles follow the uniform strain exactly.
#include <Eigen/Core>

#include "model/Model.hpp"

namespace bdem {

struct AffineElasticity {
  Eigen::Matrix3d C;    ///< Voigt matrix (Pa, per unit thickness): rows/cols xx, yy, xy
  double area = 0;      ///< the area the bonds are spread over (m^2)
  double alpha = 0;     ///< sum l^2 / area
  double bulk = 0;      ///< isotropic part: 2D bulk modulus (C11 + C22 + 2 C12) / 4
  double shear = 0;     ///< isotropic part: shear modulus (C11 + C22 - 2 C12 + 4 C33) / 8
  double E = 0, nu = 0; ///< plane-stress reading of the isotropic part
  double E_plane_strain = 0, nu_plane_strain = 0; ///< its plane-strain reading (Eq. 31-32)
  double anisotropy = 0;                          ///< ||C - C_iso||_F / ||C||_F
};

/// The affine elasticity of the model's bonds over `area` (the specimen's W x H).
AffineElasticity affine_elasticity(const Model& m, double area);

/// Closed forms for an isotropic 2D bond network, r = ks/kn: nu = (1 - r)/(3 + r),
/// E = alpha kn (1 + r)/(3 + r); and the 3D ones of the paper, Eq. 23: nu = (1 - r)/(4 + r).
double affine_nu_2d(double r);
double affine_E_2d(double alpha, double kn, double r);
double affine_nu_3d(double r);

} // namespace bdem
