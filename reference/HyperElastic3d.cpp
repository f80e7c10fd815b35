#include "reference/HyperElastic3d.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace bdem {

AffineElasticity3d affine_elasticity_3d(const std::vector<std::array<double, 3>>& bonds, double kn,
                                        double ks, double volume) {
  if (!(volume > 0))
    throw std::invalid_argument("affine_elasticity_3d: the volume must be positive");
  AffineElasticity3d a;
  a.volume = volume;
  double c[3][3][3][3] = {};
  double l2 = 0;
  for (const auto& v : bonds) {
    const double ll = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    if (!(ll > 0)) throw std::invalid_argument("affine_elasticity_3d: a bond of zero length");
    const double l = std::sqrt(ll), xi[3] = {v[0] / l, v[1] / l, v[2] / l};
    l2 += ll;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int n = 0; n < 3; ++n)
          for (int m = 0; m < 3; ++m) {
            const double four = xi[i] * xi[j] * xi[n] * xi[m];
            c[i][j][n][m] += ll * (kn * four + ks * ((i == n) * xi[j] * xi[m] - four));
          }
  }
  a.alpha = l2 / volume;
  // Voigt pairs; the energy eps:c:eps / 2 of a symmetric strain, written with engineering shears,
  // has the average of c over both pairs as its matrix.
  const int pair[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {0, 2}};
  for (int r = 0; r < 6; ++r)
    for (int s = 0; s < 6; ++s) {
      const int i = pair[r][0], j = pair[r][1], n = pair[s][0], m = pair[s][1];
      a.C(r, s) = 0.25 * (c[i][j][n][m] + c[j][i][n][m] + c[i][j][m][n] + c[j][i][m][n]) / volume;
    }
  // The isotropic part: the average of C over all rotations (Voigt's average).
  double diag = 0, off = 0, shear = 0;
  for (int r = 0; r < 3; ++r) {
    diag += a.C(r, r);
    off += a.C(r, (r + 1) % 3);
    shear += a.C(r + 3, r + 3);
  }
  a.bulk = (diag + 2 * off) / 9;
  a.shear = (diag - off + 3 * shear) / 15;
  const double lambda = a.bulk - 2 * a.shear / 3;
  Matrix6d iso = Matrix6d::Zero();
  for (int r = 0; r < 3; ++r) {
    for (int s = 0; s < 3; ++s)
      iso(r, s) = lambda + (r == s ? 2 * a.shear : 0.0);
    iso(r + 3, r + 3) = a.shear;
  }
  a.anisotropy = (a.C - iso).norm() / a.C.norm();
  a.E = 9 * a.bulk * a.shear / (3 * a.bulk + a.shear);
  a.nu = (3 * a.bulk - 2 * a.shear) / (2 * (3 * a.bulk + a.shear));
  return a;
}

double affine_E_3d(double alpha, double kn, double r) {
  return alpha * kn * (2 + 3 * r) / (3 * (4 + r));
}

SpringPair springs_for_3d(double alpha, double E, double nu) {
  if (!(alpha > 0) || !(E > 0) || !(nu > -1 && nu < 0.5))
    throw std::invalid_argument("springs_for_3d: needs alpha > 0, E > 0 and -1 < nu < 0.5 (got "
                                "alpha " +
                                std::to_string(alpha) + ", E " + std::to_string(E) + ", nu " +
                                std::to_string(nu) + ")");
  const double kn = 3 * E / (alpha * (1 - 2 * nu));
  return {kn, 3 * (1 - 4 * nu) * E / (alpha * (1 + nu) * (1 - 2 * nu))};
}

} // namespace bdem
