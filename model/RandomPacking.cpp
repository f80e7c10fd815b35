#include "model/RandomPacking.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "model/PackingRelaxer.hpp"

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

// Tuning, measured with bench/bench_packing on 1e4 to 1e6 disks of the default radii.
constexpr double kStartFraction = 0.3; // solid fraction the growth starts from
constexpr int kStages = 10;            // growth steps (equal steps of radius) before full size
constexpr int kGrowSweeps = 10;        // at most, per growth step
constexpr int kFinalSweeps = 2000;     // at most, at full size
constexpr double kGrowTol = 2e-2;  // largest overlap accepted while growing (of the mean radius)
constexpr double kFinalTol = 1e-2; // and at full size
// Over-relaxation of each pair's separation (SOR). Gauss-Seidel projection alone needs thousands
// of sweeps near jamming; 1.92 cuts that to a few hundred. The excess over a plain separation is
// capped (kOverCap of the mean radius) so that the few deep overlaps of the first sweeps do not
// fling disks across the packing.
constexpr double kOmega = 1.92, kOverCap = 0.2;
// Near contact, though, strong over-relaxation leaves each separated pair a gap, and which pairs
// end up touching then follows the sweep order: on 800 m boxes the contact fabric's anisotropy
// averaged 0.021 over 16 seeds, against 0.015 for the old plain relaxation (omega 1.2). Once the
// deepest overlap is below kGentleBelow of the mean radius the sweeps go on at kOmegaGentle: 0.010,
// and no more sweeps than before.
constexpr double kGentleBelow = 5e-2, kOmegaGentle = 1.3;
// A packing too dense to unjam (fraction 0.84 and above) never meets the tolerance, and the
// over-relaxation then keeps it agitated; after this many sweeps at one size, (omega - 1) and the
// cap are halved every 50 sweeps so that it settles as plain Gauss-Seidel would.
constexpr int kPatientSweeps = 400;
constexpr double kSkin = 1.0; // Verlet skin, of the mean (scaled) radius
/// Centres at random but stratified by area: rows about one disk high, each cut into slots as
/// wide as their disk's share of the row's area, one disk uniform in each slot. A uniform draw
/// leaves clusters denser than the target by tens of percent, which jam long before the rest;
/// this way the density is even from the start at every scale above a row. Every centre lies at
/// least its full radius inside the box.
struct Strata {
  double width, height;
  long rows;
  double row_h, per_row;
  Strata(double w, double h, std::size_t n, double total_r2)
      : width(w), height(h),
        rows(std::max(1L, std::lround(std::sqrt(static_cast<double>(n) * h / w)))),
        row_h(h / static_cast<double>(rows)), per_row(total_r2 / static_cast<double>(rows)) {}
  /// The centre of a disk of radius r after disks whose r^2 sum to `before`; u1, u2 uniform.
  Disk centre(double r, double before, double u1, double u2) const {
    const double a0 = before / per_row, a1 = (before + r * r) / per_row;
    // A slot across a row's end stays in the row holding its middle.
    const long row = std::min(rows - 1, static_cast<long>(0.5 * (a0 + a1)));
    const double s0 = std::clamp(a0 - static_cast<double>(row), 0.0, 1.0);
    const double s1 = std::clamp(a1 - static_cast<double>(row), 0.0, 1.0);
    const double u = s0 + (s1 - s0) * u1;
    const double v = static_cast<double>(row) + u2;
    return {std::clamp(u * width, r, width - r), std::clamp(v * row_h, r, height - r), r};
  }
};

} // namespace

PackingPiece RandomPacking::build_piece(Exchange& ex) const {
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
  std::uniform_real_distribution<double> U(0.0, 1.0);
  // Every rank draws the whole sequence and keeps its share (ids [k0, k1)): the radii once to
  // count them, then again with the centres. O(n) draws, O(n / ranks) memory.
  std::size_t n = 0;
  double total_r2 = 0;
  {
    std::mt19937_64 rng(seed);
    for (double area = 0; area < target_area; ++n) {
      const double r = rmin + (rmax - rmin) * U(rng);
      area += std::numbers::pi * r * r;
      total_r2 += r * r;
    }
  }
  if (n < 2) throw std::invalid_argument("random packing: the box holds fewer than 2 disks");
  const auto rank = static_cast<std::size_t>(ex.rank()),
             ranks = static_cast<std::size_t>(ex.ranks());
  const std::size_t k0 = n * rank / ranks, k1 = n * (rank + 1) / ranks;
  std::mt19937_64 rng(seed);
  std::vector<double> r0;
  r0.reserve(k1 - k0);
  double before = 0; // r^2 of the disks ahead of this rank's, summed in id order
  for (std::size_t k = 0; k < n; ++k) {
    const double r = rmin + (rmax - rmin) * U(rng);
    if (k < k0) before += r * r;
    if (k >= k0 && k < k1) r0.push_back(r);
  }
  const Strata strata(width, height, n, total_r2);
  std::vector<Disk> d;
  d.reserve(k1 - k0);
  std::vector<std::int64_t> id;
  id.reserve(k1 - k0);
  for (std::size_t k = 0; k < k1; ++k) {
    const double u1 = U(rng), u2 = U(rng);
    if (k < k0) continue;
    const double r = r0[k - k0];
    d.push_back(strata.centre(r, before, u1, u2));
    before += r * r;
    id.push_back(static_cast<std::int64_t>(k));
  }
  PackingRelaxer relaxer(width, height, rmax, static_cast<std::int64_t>(n), std::move(d), r0,
                         std::move(id), ex);
  const double rmean = 0.5 * (rmin + rmax);
  // Growth: the solid fraction rises from kStartFraction to the target in equal steps of radius.
  const double s0 = std::min(1.0, std::sqrt(kStartFraction / fraction));
  for (int stage = 0; stage <= kStages; ++stage) {
    const double s = s0 + (1 - s0) * stage / kStages;
    const bool last = stage == kStages;
    const int sweeps = last ? kFinalSweeps : kGrowSweeps;
    const double tol = (last ? kFinalTol : kGrowTol) * s * rmean;
    double omega = kOmega, cap = kOverCap * s * rmean;
    relaxer.scale(s);
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      if (sweep >= kPatientSweeps && (sweep - kPatientSweeps) % 50 == 0) {
        omega = 1 + 0.5 * (omega - 1);
        cap *= 0.5;
      }
      if (relaxer.stale(s)) relaxer.rebuild(s, kSkin * s * rmean);
      const double worst = relaxer.sweep(omega, cap);
      if (worst < kGentleBelow * s * rmean) omega = std::min(omega, kOmegaGentle);
      // The sweep's deepest overlap bounds what it leaves only if the list was complete all along.
      if (worst < tol && !relaxer.stale(s)) break;
    }
  }
  PackingPiece piece;
  piece.total = static_cast<std::int64_t>(n);
  piece.particles.reserve(relaxer.size());
  piece.id.reserve(relaxer.size());
  for (std::size_t k = 0; k < relaxer.size(); ++k) {
    const Disk& q = relaxer.disk(k);
    piece.particles.add(q.x, q.y, relaxer.full_radius(k), density);
    piece.id.push_back(relaxer.id(k));
  }
  return piece;
}

Particles RandomPacking::build() const {
  OneRank alone;
  const PackingPiece piece = build_piece(alone);
  const std::size_t n = piece.particles.size();
  std::vector<std::size_t> at(n); // id -> place in the piece
  for (std::size_t k = 0; k < n; ++k)
    at[static_cast<std::size_t>(piece.id[k])] = k;
  Particles p;
  p.reserve(n);
  for (std::size_t k : at)
    p.copy_from(piece.particles, k);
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
