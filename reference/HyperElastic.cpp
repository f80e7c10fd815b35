#include "reference/HyperElastic.hpp"

#include <cmath>

namespace bdem {

AffineElasticity affine_elasticity(const Model& m, double area) {
  AffineElasticity a;
  a.area = area;
  double c[2][2][2][2] = {};
  const double kn = m.law.kn, ks = m.law.ks;
  double l2 = 0;
  for (std::size_t b = 0; b < m.bonds.size(); ++b) {
    const double xi[2] = {m.bonds.nx[b], m.bonds.ny[b]}, l = m.bonds.length[b];
    l2 += l * l;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int n = 0; n < 2; ++n)
          for (int q = 0; q < 2; ++q) {
            const double four = xi[i] * xi[j] * xi[n] * xi[q];
            c[i][j][n][q] += l * l * (kn * four + ks * ((i == n) * xi[j] * xi[q] - four));
          }
  }
  a.alpha = l2 / area;
  // Eq. 19 in 2D: column pairs symmetrised, because the strain is symmetric.
  const int pair[3][2] = {{0, 0}, {1, 1}, {0, 1}};
  for (int r = 0; r < 3; ++r)
    for (int s = 0; s < 3; ++s) {
      const int i = pair[r][0], j = pair[r][1], n = pair[s][0], q = pair[s][1];
      a.C(r, s) = 0.5 * (c[i][j][n][q] + c[i][j][q][n]) / area;
    }
  // Isotropic part: the average of C over all rotations of the plane.
  a.bulk = (a.C(0, 0) + a.C(1, 1) + 2 * a.C(0, 1)) / 4;
  a.shear = (a.C(0, 0) + a.C(1, 1) - 2 * a.C(0, 1) + 4 * a.C(2, 2)) / 8;
  const double lambda = a.bulk - a.shear;
  Eigen::Matrix3d iso;
  iso << lambda + 2 * a.shear, lambda, 0, lambda, lambda + 2 * a.shear, 0, 0, 0, a.shear;
  a.anisotropy = (a.C - iso).norm() / a.C.norm();
  a.E = 4 * a.bulk * a.shear / (a.bulk + a.shear);
  a.nu = (a.bulk - a.shear) / (a.bulk + a.shear);
  a.nu_plane_strain = a.nu / (1 + a.nu);
  a.E_plane_strain = a.E * (1 + 2 * a.nu) / ((1 + a.nu) * (1 + a.nu));
  return a;
}

double affine_nu_2d(double r) {
  return (1 - r) / (3 + r);
}
double affine_E_2d(double alpha, double kn, double r) {
  return alpha * kn * (1 + r) / (3 + r);
}
double affine_nu_3d(double r) {
  return (1 - r) / (4 + r);
}

} // namespace bdem
