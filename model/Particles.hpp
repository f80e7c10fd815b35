#pragma once
// Disk state as a structure of arrays: the explicit solver streams through x, y, ... one array at a
// time, and the implicit assembly only needs geometry.
#include <cstddef>
#include <vector>

namespace bdem {

/// Disks per unit thickness. Each carries three DOFs: ux, uy and theta.
struct Particles {
  std::vector<double> x, y, radius;
  std::vector<double> mass;    ///< rho * pi * R^2 (per unit thickness)
  std::vector<double> inertia; ///< mass * R^2 / 2 (solid disk)

  std::size_t size() const { return x.size(); }
  void reserve(std::size_t n);
  void add(double px, double py, double r, double density);
  /// Appends disk k of `from` as it is (mass and inertia included).
  void copy_from(const Particles& from, std::size_t k);
};

/// Axis-aligned bounds of the disks (not of their centres).
struct Bounds {
  double xmin, xmax, ymin, ymax;
  double width() const { return xmax - xmin; }
  double height() const { return ymax - ymin; }
};
Bounds disk_bounds(const Particles& p);

} // namespace bdem
