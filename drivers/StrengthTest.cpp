#include "drivers/StrengthTest.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bdem {

double StrengthGeometry::stress(double force) const {
  return brazilian ? 2 * force / (std::numbers::pi * breadth) : force / breadth;
}

Particles cut_disk_specimen(const Particles& p, double& diameter) {
  double xmin = p.x[0], xmax = xmin, ymin = p.y[0], ymax = ymin;
  for (std::size_t k = 0; k < p.size(); ++k) {
    xmin = std::min(xmin, p.x[k] - p.radius[k]), xmax = std::max(xmax, p.x[k] + p.radius[k]);
    ymin = std::min(ymin, p.y[k] - p.radius[k]), ymax = std::max(ymax, p.y[k] + p.radius[k]);
  }
  const double cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
  const double R = 0.5 * std::min(xmax - xmin, ymax - ymin);
  Particles out;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (std::hypot(p.x[k] - cx, p.y[k] - cy) + p.radius[k] <= R) out.copy_from(p, k);
  diameter = 2 * R;
  return out;
}

double platen_friction(const CaseConfig& c) {
  return c.test.platen_friction.value_or(c.test.type == "brazilian" ? 0.5 : 0.0);
}

StrengthGeometry strength_geometry(const CaseConfig& c, const Particles& p) {
  StrengthGeometry g;
  g.brazilian = c.test.type == "brazilian";
  g.specimen = disk_bounds(p);
  // The disk cut from a packing is round to a disk's size: its diameter the mean of its extents.
  g.breadth = g.brazilian ? 0.5 * (g.specimen.width() + g.specimen.height()) : g.specimen.width();
  g.length = g.specimen.height();
  g.top_y = g.specimen.ymax, g.bottom_y = g.specimen.ymin;
  g.speed = c.test.velocity;
  g.cx = 0.5 * (g.specimen.xmin + g.specimen.xmax);
  if (g.brazilian && c.test.jaw_width) {
    const double jaw = *c.test.jaw_width;
    if (!(jaw < g.breadth))
      throw CaseError(c.file + ": test.jaw_width = " + std::to_string(jaw) +
                      " m is not less than the disk's diameter " + std::to_string(g.breadth) +
                      " m");
    g.platen_half_width = 0.5 * jaw;
    // The jaws start touching: at the lowest and highest rim within their reach.
    g.top_y = -INFINITY, g.bottom_y = INFINITY;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double dx = std::max(0.0, std::abs(p.x[k] - g.cx) - g.platen_half_width);
      if (dx >= p.radius[k]) continue;
      const double h = std::sqrt(p.radius[k] * p.radius[k] - dx * dx);
      g.top_y = std::max(g.top_y, p.y[k] + h);
      g.bottom_y = std::min(g.bottom_y, p.y[k] - h);
    }
  } else {
    g.platen_half_width = 1.5 * g.specimen.width();
  }
  return g;
}

std::vector<SegmentWall> strength_platens(const CaseConfig& c, const StrengthGeometry& g) {
  const double kn = c.wall_kn(), ks = c.contacts.ks_ratio.value_or(c.bonds.ks_ratio) * kn;
  const double half = g.platen_half_width;
  auto platen = [&](const char* name, double y, double vy) {
    SegmentWall w;
    w.name = name;
    w.ax = g.cx - half, w.ay = y, w.bx = g.cx + half, w.by = y;
    w.vy = vy;
    w.kn = kn, w.ks = ks, w.friction = platen_friction(c);
    return w;
  };
  return {platen("bottom", g.bottom_y, 0), platen("top", g.top_y, -g.speed)};
}

} // namespace bdem
