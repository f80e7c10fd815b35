#include "model/Particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace bdem {

// z is not reserved: a 2D model keeps it empty, without capacity (CubicPacking reserves it).
void Particles::reserve(std::size_t n) {
  for (auto* v : {&x, &y, &radius, &mass, &inertia})
    v->reserve(n);
}

void Particles::add(double px, double py, double r, double density) {
  if (!z.empty()) throw std::logic_error("Particles::add: a disk among spheres (3D particles)");
  const double m = density * std::numbers::pi * r * r;
  x.push_back(px);
  y.push_back(py);
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.5 * m * r * r);
}

void Particles::add_sphere(double px, double py, double pz, double r, double density) {
  if (z.size() != x.size())
    throw std::logic_error("Particles::add_sphere: a sphere among disks (2D particles)");
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  x.push_back(px);
  y.push_back(py);
  z.push_back(pz);
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);
}

void Particles::copy_from(const Particles& from, std::size_t k) {
  if (!x.empty() && is_3d() != from.is_3d())
    throw std::logic_error("Particles::copy_from: 2D and 3D particles mixed");
  if (from.is_3d()) z.push_back(from.z[k]);
  x.push_back(from.x[k]);
  y.push_back(from.y[k]);
  radius.push_back(from.radius[k]);
  mass.push_back(from.mass[k]);
  inertia.push_back(from.inertia[k]);
}

Bounds disk_bounds(const Particles& p) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Bounds b{inf, -inf, inf, -inf};
  for (std::size_t i = 0; i < p.size(); ++i) {
    b.xmin = std::min(b.xmin, p.x[i] - p.radius[i]);
    b.xmax = std::max(b.xmax, p.x[i] + p.radius[i]);
    b.ymin = std::min(b.ymin, p.y[i] - p.radius[i]);
    b.ymax = std::max(b.ymax, p.y[i] + p.radius[i]);
  }
  return b;
}

} // namespace bdem
