#include "model/RandomPacking.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace bdem {
namespace {

// A uniform cell grid over the box, rebuilt by counting sort (O(n), no allocation after the first).
struct Grid {
  double cell = 1, x0 = 0, y0 = 0;
  long nx = 1, ny = 1;
  std::vector<long> start, fill;
  std::vector<std::int32_t> members;
  void build(const std::vector<double>& x, const std::vector<double>& y, double width,
             double height, double c) {
    cell = c;
    nx = std::max(1L, static_cast<long>(width / c));
    ny = std::max(1L, static_cast<long>(height / c));
    start.assign(nx * ny + 1, 0);
    members.resize(x.size());
    for (std::size_t k = 0; k < x.size(); ++k)
      ++start[index(x[k], y[k]) + 1];
    for (std::size_t c2 = 1; c2 < start.size(); ++c2)
      start[c2] += start[c2 - 1];
    fill.assign(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < x.size(); ++k)
      members[fill[index(x[k], y[k])]++] = static_cast<std::int32_t>(k);
  }
  long cx(double x) const { return std::clamp(static_cast<long>((x - x0) / cell), 0L, nx - 1); }
  long cy(double y) const { return std::clamp(static_cast<long>((y - y0) / cell), 0L, ny - 1); }
  long index(double x, double y) const { return cy(y) * nx + cx(x); }
  /// Calls f(j) for every j > i in the 3 x 3 cells around cell (gx, gy): each pair once.
  template <class F>
  void for_each_later_neighbour(long i, long gx, long gy, F&& f) const {
    for (long yy = std::max(0L, gy - 1); yy <= std::min(ny - 1, gy + 1); ++yy)
      for (long xx = std::max(0L, gx - 1); xx <= std::min(nx - 1, gx + 1); ++xx) {
        const long c = yy * nx + xx;
        for (long m = start[c]; m < start[c + 1]; ++m)
          if (members[m] > i) f(static_cast<long>(members[m]));
      }
  }
};

} // namespace

Particles RandomPacking::build() const {
  if (!(width > 0 && height > 0))
    throw std::invalid_argument("random packing: width and height must be > 0");
  if (!(rmin > 0 && rmax >= rmin))
    throw std::invalid_argument("random packing: need 0 < rmin <= rmax");
  if (2 * rmax > std::min(width, height))
    throw std::invalid_argument("random packing: the largest disk does not fit in the box");
  // Radii drawn until the disks' area reaches the target: the fraction is met exactly, not
  // only in expectation.
  const double target_area = fraction * width * height;
  const double mean_r2 = (rmin * rmin + rmin * rmax + rmax * rmax) / 3;
  if (target_area / (std::numbers::pi * mean_r2) > 5e7)
    throw std::invalid_argument("random packing: more than 5e7 disks");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> x, y, r;
  for (double area = 0; area < target_area;) {
    r.push_back(rmin + (rmax - rmin) * U(rng));
    area += std::numbers::pi * r.back() * r.back();
  }
  const std::size_t n = r.size();
  if (n < 2) throw std::invalid_argument("random packing: the box holds fewer than 2 disks");
  x.resize(n);
  y.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] = width * U(rng);
    y[k] = height * U(rng);
  }
  const double rmean = 0.5 * (rmin + rmax);
  std::vector<double> rs(n);
  const double relax = 1.2; // mild over-relaxation of each separation
  Grid grid;
  // Growth: the solid fraction rises from about 0.3 to the target in equal steps of radius.
  const int stages = 60;
  const double s0 = std::sqrt(0.3 / fraction);
  for (int stage = 0; stage <= stages; ++stage) {
    const double s = s0 + (1 - s0) * stage / stages;
    for (std::size_t k = 0; k < n; ++k)
      rs[k] = s * r[k];
    const bool last = stage == stages;
    // Stop relaxing once the worst overlap is 1% of the mean radius (2% while growing): the
    // packing's criteria are a mean below 0.5% and a maximum below 5%.
    const int sweeps = last ? 2000 : 40;
    const double tol = (last ? 1e-2 : 2e-2) * s * rmean;
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      for (std::size_t k = 0; k < n; ++k) { // the box's sides are hard
        x[k] = std::clamp(x[k], rs[k], width - rs[k]);
        y[k] = std::clamp(y[k], rs[k], height - rs[k]);
      }
      grid.build(x, y, width, height, 2 * s * rmax);
      double worst = 0;
      // Gauss-Seidel: each overlapping pair is separated at once, both disks moving half the
      // overlap, so later pairs see the update; far faster than simultaneous (Jacobi) moves near
      // jamming, serial and so deterministic.
      for (long c = 0; c < grid.nx * grid.ny; ++c) {
        const long gx = c % grid.nx, gy = c / grid.nx;
        for (long a = grid.start[c]; a < grid.start[c + 1]; ++a) {
          const long i = grid.members[a];
          grid.for_each_later_neighbour(i, gx, gy, [&](long j) {
            const double ex = x[i] - x[j], ey = y[i] - y[j];
            const double d2 = ex * ex + ey * ey, reach = rs[i] + rs[j];
            if (d2 >= reach * reach) return;
            const double d = std::sqrt(d2);
            const double ov = reach - d;
            worst = std::max(worst, ov);
            // Coincident centres (possible at the start): separate along x.
            const double ux = d > 0 ? ex / d : 1.0, uy = d > 0 ? ey / d : 0.0;
            const double h = 0.5 * relax * ov;
            x[i] = std::clamp(x[i] + h * ux, rs[i], width - rs[i]);
            y[i] = std::clamp(y[i] + h * uy, rs[i], height - rs[i]);
            x[j] = std::clamp(x[j] - h * ux, rs[j], width - rs[j]);
            y[j] = std::clamp(y[j] - h * uy, rs[j], height - rs[j]);
          });
        }
      }
      if (worst < tol) break;
    }
  }
  Particles p;
  p.reserve(n);
  for (std::size_t k = 0; k < n; ++k)
    p.add(x[k], y[k], r[k], density);
  return p;
}

PackingQuality packing_quality(const Particles& p, double width, double height, double touch,
                               double margin) {
  PackingQuality q;
  const std::size_t n = p.size();
  if (n == 0) return q;
  double area = 0, rmean = 0, rmax = 0;
  for (std::size_t k = 0; k < n; ++k) {
    area += std::numbers::pi * p.radius[k] * p.radius[k];
    rmean += p.radius[k] / static_cast<double>(n);
    rmax = std::max(rmax, p.radius[k]);
  }
  q.fraction = area / (width * height);
  Grid grid;
  grid.build(p.x, p.y, width, height, 2 * rmax + touch * rmean);
  double f[2][2] = {}, sum_ov = 0;
  std::size_t fabric = 0;
  const double edge = margin * 2 * rmean;
  for (long i = 0; i < static_cast<long>(n); ++i) {
    const long gx = grid.cx(p.x[i]), gy = grid.cy(p.y[i]);
    grid.for_each_later_neighbour(i, gx, gy, [&](long j) {
      const double ex = p.x[j] - p.x[i], ey = p.y[j] - p.y[i];
      const double d = std::sqrt(ex * ex + ey * ey);
      const double ov = p.radius[i] + p.radius[j] - d;
      if (ov < -touch * rmean) return;
      ++q.contacts;
      sum_ov += std::max(0.0, ov);
      q.max_overlap = std::max(q.max_overlap, std::max(0.0, ov) / rmean);
      const double mx = 0.5 * (p.x[i] + p.x[j]), my = 0.5 * (p.y[i] + p.y[j]);
      if (mx > edge && mx < width - edge && my > edge && my < height - edge && d > 0) {
        const double nx = ex / d, ny = ey / d;
        f[0][0] += nx * nx;
        f[0][1] += nx * ny;
        f[1][1] += ny * ny;
        ++fabric;
      }
    });
  }
  q.mean_overlap = q.contacts ? sum_ov / static_cast<double>(q.contacts) / rmean : 0;
  if (fabric) {
    // Deviatoric part of the fabric tensor F = <n n>, whose trace is 1: ||F - I/2|| (Frobenius).
    const double a = f[0][0] / fabric - 0.5, b = f[0][1] / fabric, c = f[1][1] / fabric - 0.5;
    q.fabric_anisotropy = std::sqrt(a * a + 2 * b * b + c * c);
  }
  return q;
}

} // namespace bdem
