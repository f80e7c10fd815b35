// What the DLSM's tests share: an affine displacement field, the sum of an interaction's actions,
// dense copies of the sparse matrices (for Eigen's spectra), and the strain and rotation the patch
// tests apply.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "interactions/Interaction.hpp"
#include "linalg/SparseMatrix.hpp"
#include "linalg/SymmetricMatrix.hpp"
#include "model/Particles.hpp"

namespace bdem::test {

// An arbitrary symmetric strain and an arbitrary skew rotation, of size 1e-3, and a shift.
inline constexpr double kStrain[9] = {1.0e-3,  0.4e-3,  -0.7e-3, 0.4e-3, -0.6e-3,
                                      0.25e-3, -0.7e-3, 0.25e-3, 0.8e-3};
inline constexpr double kRotation[9] = {0, -0.9e-3, 0.3e-3, 0.9e-3, 0, -0.5e-3, -0.3e-3, 0.5e-3, 0};
inline constexpr double kShift[3] = {0.3, -0.2, 0.1};

/// u = t + H x at every particle (H row-major).
inline std::vector<double> affine_field(const Particles& P, const double H[9], const double t[3]) {
  std::vector<double> u(3 * P.size());
  for (std::size_t p = 0; p < P.size(); ++p) {
    const double x[3] = {P.x[p], P.y[p], P.z[p]};
    for (int a = 0; a < 3; ++a)
      u[3 * p + a] = t[a] + H[3 * a] * x[0] + H[3 * a + 1] * x[1] + H[3 * a + 2] * x[2];
  }
  return u;
}

/// The sum of the interaction's actions at u (full vectors).
inline std::vector<double> internal_force(const Interaction& in, const std::vector<double>& u) {
  std::vector<double> r(u.size(), 0.0);
  for (std::size_t k = 0; k < in.size(); ++k)
    in.add_internal_force(k, u.data(), r.data());
  return r;
}

inline Eigen::MatrixXd dense(const SparseMatrix& K) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(K.n, K.n);
  for (long col = 0; col < K.n; ++col)
    for (long k = K.colptr[col]; k < K.colptr[col + 1]; ++k)
      D(K.rowind[k], col) = K.values[k];
  return D;
}

/// Both triangles of the stored lower one.
inline Eigen::MatrixXd dense(const SymmetricMatrix& K) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(K.n, K.n);
  for (long col = 0; col < K.n; ++col)
    for (long k = K.colptr[col]; k < K.colptr[col + 1]; ++k)
      D(K.rowind[k], col) = D(col, K.rowind[k]) = K.values[k];
  return D;
}

} // namespace bdem::test
