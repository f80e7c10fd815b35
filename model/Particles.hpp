#pragma once
// Disk state as a structure of arrays: the explicit solver streams through x, y, ... one array at a
// time, and the implicit assembly only needs geometry.
//
// 2D and 3D: a 2D model (every packing of the bonded-disk and central laws) leaves z empty, so its
// arrays, its memory and everything computed from them are exactly what they were before 3D
// existed; a 3D model (model/CubicPacking, the DLSM) holds one z per particle. Mixing the two in
// one set of particles is refused.
#include <cstddef>
#include <vector>

namespace bdem {

/// Disks per unit thickness (2D), or spheres (3D). What DOFs they carry is the model's
/// DofLayout's: ux, uy, theta for the bonded disks, translations only for points.
struct Particles {
  std::vector<double> x, y, radius;
  std::vector<double> z;       ///< 3D only: empty in a 2D model, one per particle in a 3D one
  std::vector<double> mass;    ///< 2D: rho * pi * R^2 (per unit thickness); 3D: rho 4/3 pi R^3
  std::vector<double> inertia; ///< 2D: mass * R^2 / 2 (solid disk); 3D: 2/5 mass R^2 (sphere)

  std::size_t size() const { return x.size(); }
  /// Whether the particles are spheres with a z coordinate (false for an empty set).
  bool is_3d() const { return !z.empty(); }
  void reserve(std::size_t n);
  /// Appends a disk; std::logic_error on 3D particles.
  void add(double px, double py, double r, double density);
  /// Appends a sphere; std::logic_error on 2D particles (a non-empty set without z).
  void add_sphere(double px, double py, double pz, double r, double density);
  /// Appends disk k of `from` as it is (mass and inertia included).
  void copy_from(const Particles& from, std::size_t k);
};

/// Axis-aligned bounds of the disks (not of their centres), in x and y (of spheres too).
struct Bounds {
  double xmin, xmax, ymin, ymax;
  double width() const { return xmax - xmin; }
  double height() const { return ymax - ymin; }
};
Bounds disk_bounds(const Particles& p);

} // namespace bdem
