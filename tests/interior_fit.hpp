// The interior's least-squares strain of a pressed cubic block, the tests' own reading (written
// independently of drivers/Ucs3dTest's, which the CLI tests check against it): u = u0 + G (x - xc)
// fitted over the particles in the middle half of the block along each axis.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "model/Particles.hpp"

namespace bdem::test {

struct InteriorFit {
  double nu_x, nu_z; // -G_xx / G_yy, -G_zz / G_yy
  double E_fit;      // (F / (L_x L_z)) / |G_yy|, F the top platen's force
};

// L: the block's extent along x, y, z (its corner at the origin); u: 3 values per particle.
inline InteriorFit interior_fit(const Particles& P, const std::vector<double>& u, const double L[3],
                                double top_force) {
  std::vector<Eigen::Vector4d> rows;
  std::vector<Eigen::Vector3d> us;
  for (std::size_t p = 0; p < P.size(); ++p) {
    const double x[3] = {P.x[p], P.y[p], P.z[p]};
    bool inside = true;
    for (int a = 0; a < 3; ++a)
      inside = inside && x[a] >= L[a] / 4 && x[a] <= 3 * L[a] / 4;
    if (!inside) continue;
    rows.emplace_back(1, x[0] - L[0] / 2, x[1] - L[1] / 2, x[2] - L[2] / 2);
    us.emplace_back(u[3 * p], u[3 * p + 1], u[3 * p + 2]);
  }
  Eigen::MatrixXd A(rows.size(), 4), U(rows.size(), 3);
  for (std::size_t k = 0; k < rows.size(); ++k)
    A.row(k) = rows[k].transpose(), U.row(k) = us[k].transpose();
  const Eigen::MatrixXd G = A.colPivHouseholderQr().solve(U); // row 1 + b: d/dx_b
  const double exx = G(1, 0), eyy = G(2, 1), ezz = G(3, 2);
  return {-exx / eyy, -ezz / eyy, top_force / (L[0] * L[2]) / std::abs(eyy)};
}

} // namespace bdem::test
