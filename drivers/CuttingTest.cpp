#include "drivers/CuttingTest.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bdem {

CuttingGeometry cutting_geometry(const CaseConfig& c, const Particles& p) {
  CuttingGeometry g;
  g.block = disk_bounds(p);
  const double W = g.block.width(), H = g.block.height();
  g.depth = c.test.cut_depth.value_or(0.1 * H);
  if (!(g.depth < H))
    throw CaseError(c.file + ": test.cut_depth = " + std::to_string(g.depth) +
                    " m is not less than the block's height " + std::to_string(H) + " m");
  g.angle = c.test.cutter_angle * std::numbers::pi / 180;
  g.speed = c.test.cutter_speed;
  g.length = c.test.cut_length.value_or(0.5 * W);
  double rmax = 0;
  for (double r : p.radius)
    rmax = std::max(rmax, r);
  // Starting clear of the block: the face leans back from the tip, so the tip leads.
  g.tip_x = g.block.xmin - rmax;
  g.tip_y = g.block.ymax - g.depth;
  return g;
}

CutSurface cut_surface(const Particles& p, const std::vector<double>& u, const DofLayout& L,
                       const std::vector<int>& fragment_of_disk, const CuttingGeometry& g,
                       double tip_x) {
  CutSurface s;
  double dmean = 0;
  for (double r : p.radius)
    dmean += 2 * r / static_cast<double>(p.size());
  s.bin_width = dmean;
  s.from_x = g.block.xmin;
  s.to_x = std::min(tip_x, g.block.xmax) - 2 * dmean;
  if (!(s.to_x > s.from_x)) return s;
  const std::size_t bins = static_cast<std::size_t>(std::ceil((s.to_x - s.from_x) / dmean));
  std::vector<double> top(bins, -INFINITY);
  const auto nc = static_cast<std::size_t>(L.components);
  const auto ax = static_cast<std::size_t>(L.translation(0)),
             ay = static_cast<std::size_t>(L.translation(1));
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (fragment_of_disk[k] != 0) continue;
    const double x = p.x[k] + u[nc * k + ax], y = p.y[k] + u[nc * k + ay] + p.radius[k];
    if (x < s.from_x || x >= s.to_x) continue;
    const auto b = std::min(bins - 1, static_cast<std::size_t>((x - s.from_x) / dmean));
    top[b] = std::max(top[b], y);
  }
  for (std::size_t b = 0; b < bins; ++b)
    if (std::isfinite(top[b])) {
      s.x.push_back(s.from_x + (static_cast<double>(b) + 0.5) * dmean);
      s.height.push_back(top[b]);
    }
  if (s.height.empty()) return s;
  double mean = 0;
  for (double h : s.height)
    mean += h / static_cast<double>(s.height.size());
  double sq = 0;
  for (double h : s.height)
    sq += (h - mean) * (h - mean) / static_cast<double>(s.height.size());
  s.mean_depth = g.block.ymax - mean;
  s.rms_roughness = std::sqrt(sq);
  const auto [lo, hi] = std::minmax_element(s.height.begin(), s.height.end());
  s.peak_to_valley = *hi - *lo;
  return s;
}

std::vector<SegmentWall> cutting_walls(const CaseConfig& c, const CuttingGeometry& g) {
  const double kn = c.wall_kn(), ks = c.contacts.ks_ratio.value_or(c.bonds.ks_ratio) * kn;
  const double mu = c.contacts.friction;
  const Bounds& b = g.block;
  const double margin = 0.5 * b.height();
  auto wall = [&](const char* name, double ax, double ay, double bx, double by, double vx) {
    SegmentWall w;
    w.name = name;
    w.ax = ax, w.ay = ay, w.bx = bx, w.by = by;
    w.vx = vx;
    w.kn = kn, w.ks = ks, w.friction = mu;
    return w;
  };
  // The face rises from the tip, leaning back by the rake angle, well above the block's top.
  const double rise = g.depth + margin;
  return {
      wall("bottom", b.xmin - margin, b.ymin, b.xmax + margin, b.ymin, 0),
      wall("right", b.xmax, b.ymin - margin, b.xmax, b.ymax + margin, 0),
      wall("left", b.xmin, b.ymin - margin, b.xmin, b.ymax - g.depth, 0),
      wall("cutter_face", g.tip_x, g.tip_y, g.tip_x - rise * std::tan(g.angle), g.tip_y + rise,
           g.speed),
      wall("cutter_flank", g.tip_x - margin, g.tip_y, g.tip_x, g.tip_y, g.speed),
  };
}

} // namespace bdem
