#include "model/Particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace bdem {

void Particles::reserve(std::size_t n) {
  for (auto* v : {&x, &y, &radius, &mass, &inertia})
    v->reserve(n);
}

void Particles::add(double px, double py, double r, double density) {
  const double m = density * std::numbers::pi * r * r;
  x.push_back(px);
  y.push_back(py);
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(0.5 * m * r * r);
}

void Particles::copy_from(const Particles& from, std::size_t k) {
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
