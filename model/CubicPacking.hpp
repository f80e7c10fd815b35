#pragma once
// The 3D lattice of the paper's DLSM comparison (Sec. 3.3.1, "Cubic-II" of Zhao et al. 2011): a
// simple cubic lattice of spheres of diameter d, each bonded to its 6 face neighbours (length d)
// and its 12 edge-diagonal neighbours (length sqrt(2) d).
//
// Its affine (hyper-elastic) theory is isotropic: per lattice site there are 3 face bonds and 6
// edge bonds (each bond shared by two sites), and
//   sum_b l^2 xi_i xi_j xi_n xi_m = d^2 (delta_ij delta_nm + delta_in delta_jm + delta_im delta_jn)
// per site (face bonds give d^2 to each 1111, edge bonds 2 d^2 to 1111 and d^2 to 1122), which is
// the isotropic fourth-order tensor. With alpha = sum l^2 / V = (3 d^2 + 6 * 2 d^2) / d^3 = 15 / d
// the elastic tensor is Eq. 20's, alpha / 15 = 1 / d: C_1111 = (3 kn + 2 ks) / d,
// C_1122 = (kn - ks) / d, C_1212 = (kn + 1.5 ks) / d, and Eq. 21-23 hold with alpha = 15 / d.
#include <cstddef>

#include "model/Bonds.hpp"
#include "model/Particles.hpp"

namespace bdem {

struct CubicPacking {
  int nx = 10, ny = 10, nz = 10; ///< spheres along x, y and z
  double diameter = 20;          ///< d (m): the lattice spacing, twice the radius
  double density = 2700;

  /// Sphere (ix, iy, iz), 0 <= ix < nx, ..., has id ix + nx (iy + ny iz) and its centre at
  /// ((ix + 1/2) d, (iy + 1/2) d, (iz + 1/2) d): the block fills [0, nx d] x [0, ny d] x [0, nz d].
  std::size_t id(int ix, int iy, int iz) const;
  std::size_t size() const;
  /// The spheres; std::invalid_argument unless every count is at least 1 and d > 0.
  Particles build() const;
  /// The face and edge-diagonal bonds of build()'s spheres, sorted by (i, j) with i < j, with
  /// their unit normals (nx, ny, nz), lengths and gaps (0 for face bonds, (sqrt 2 - 1) d for the
  /// diagonals).
  Bonds bonds() const;
  /// What bonds() gives, by formula: faces (nx-1) ny nz + nx (ny-1) nz + nx ny (nz-1), and two
  /// diagonals across each square face of the lattice's cells:
  /// 2 [(nx-1)(ny-1) nz + nx (ny-1)(nz-1) + (nx-1) ny (nz-1)].
  std::size_t bond_count() const;
  /// sum l^2 / V of the infinite lattice: 15 / d.
  double alpha() const { return 15 / diameter; }
};

} // namespace bdem
