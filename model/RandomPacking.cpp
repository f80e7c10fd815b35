#include "model/RandomPacking.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

namespace bdem {
namespace {

// Below this many disks the sweeps run on one thread: a sweep of a small box is shorter than the
// barriers between its colours, and with more threads than free cores (ctest -j, another job)
// every barrier waits for a time slice. Same packing either way (the strips do not change).
constexpr long parallel_min = 20000;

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
constexpr long kStrips = 32;  // fixed by geometry, never by the thread count

struct Disk {
  double x, y, r; // r: the current, scaled radius
};

// The disks being relaxed. They are kept sorted by strip, then cell row, then cell column (cells
// at least a pair's reach + skin wide; strips are bands of whole cell columns, side by side along
// the box's longer side), so that a strip is a contiguous index range and a pair's disks are
// neighbours in memory. The Verlet list holds every pair (i, j > i) closer than reach + skin when
// it was built; it stays complete until some disk has moved, or grown, by half the skin.
class Relaxer {
public:
  Relaxer(double width, double height, double rmax, std::vector<Disk> d, std::vector<double> r0)
      : width_(width), height_(height), rmax_(rmax), d_(std::move(d)), r0_(std::move(r0)),
        id_(d_.size()) {
    for (std::size_t k = 0; k < id_.size(); ++k)
      id_[k] = static_cast<std::int32_t>(k);
  }

  /// Scales the radii to s times full size and pushes disks back inside the box.
  void scale(double s) {
    const long n = size();
#pragma omp parallel for schedule(static) if (n >= parallel_min)
    for (long k = 0; k < n; ++k) {
      Disk& q = d_[k];
      q.r = s * r0_[k];
      q.x = std::clamp(q.x, q.r, width_ - q.r);
      q.y = std::clamp(q.y, q.r, height_ - q.r);
    }
  }

  /// Whether a pair missing from the list may overlap now, at scale s: a missing pair was at
  /// least a skin apart when the list was built, and each of its disks has since moved by at most
  /// the largest displacement and grown by at most (s - s_built) rmax.
  bool stale(double s) const {
    if (pstart_.empty()) return true;
    const long n = size();
    double d2 = 0;
#pragma omp parallel for reduction(max : d2) schedule(static) if (n >= parallel_min)
    for (long k = 0; k < n; ++k) {
      const double ex = d_[k].x - xb_[k], ey = d_[k].y - yb_[k];
      d2 = std::max(d2, ex * ex + ey * ey);
    }
    return std::sqrt(d2) + (s - s_built_) * rmax_ >= 0.5 * skin_;
  }

  void rebuild(double s, double skin) {
    skin_ = skin;
    s_built_ = s;
    sort_into_cells(s);
    list_pairs();
  }

  /// One Gauss-Seidel sweep over the pair list; returns the deepest overlap met. Strips of one
  /// colour share no disk (a pair's disks lie in one strip or in two neighbouring ones, and a pair
  /// belongs to the strip of its first disk), so each colour's strips run in parallel and the
  /// result is the serial one.
  double sweep(double omega, double cap) {
    double worst = 0;
    const long strips = static_cast<long>(strip_begin_.size()) - 1;
    const bool parallel = size() >= parallel_min;
    for (long colour = 0; colour < 2; ++colour) {
#pragma omp parallel for reduction(max : worst) schedule(dynamic, 1) if (parallel)
      for (long st = colour; st < strips; st += 2)
        worst = std::max(worst, sweep_strip(st, omega, cap));
    }
    return worst;
  }

  /// The disks in the order they were drawn.
  std::vector<Disk> disks() const {
    std::vector<Disk> out(d_.size());
    for (std::size_t k = 0; k < d_.size(); ++k)
      out[id_[k]] = d_[k];
    return out;
  }

private:
  long size() const {
    return static_cast<long>(d_.size());
  }

  double sweep_strip(long st, double omega, double cap) {
    double worst = 0;
    const double w = width_, h = height_;
    for (long i = strip_begin_[st]; i < strip_begin_[st + 1]; ++i) {
      double xi = d_[i].x, yi = d_[i].y;
      const double ri = d_[i].r;
      for (std::int64_t m = pstart_[i]; m < pstart_[i + 1]; ++m) {
        Disk& b = d_[pj_[m]];
        const double ex = xi - b.x, ey = yi - b.y;
        const double d2 = ex * ex + ey * ey, reach = ri + b.r;
        if (d2 >= reach * reach) continue;
        const double dist = std::sqrt(d2);
        const double ov = reach - dist;
        worst = std::max(worst, ov);
        const double step = 0.5 * (ov + std::min((omega - 1) * ov, cap));
        // Coincident centres (possible at the start): separate along x.
        const double ux = dist > 0 ? ex / dist : 1.0, uy = dist > 0 ? ey / dist : 0.0;
        // What a side holds back from one disk the other takes, and back: a disk against a wall
        // would otherwise halve every separation it is in, and dense layers along the sides would
        // be the last to relax.
        const double tx = xi + step * ux, ty = yi + step * uy;
        xi = std::clamp(tx, ri, w - ri);
        yi = std::clamp(ty, ri, h - ri);
        const double bx = b.x - step * ux - (tx - xi), by = b.y - step * uy - (ty - yi);
        b.x = std::clamp(bx, b.r, w - b.r);
        b.y = std::clamp(by, b.r, h - b.r);
        xi = std::clamp(xi - (bx - b.x), ri, w - ri);
        yi = std::clamp(yi - (by - b.y), ri, h - ri);
      }
      d_[i].x = xi;
      d_[i].y = yi;
    }
    return worst;
  }

  void sort_into_cells(double s) {
    const long n = size();
    // Cells no smaller than the mean area per disk keep the tables O(n) for sparse packings.
    const double c =
        std::max(2 * s * rmax_ + skin_, std::sqrt(width_ * height_ / static_cast<double>(n)));
    // u runs along the longer side, which the strips cut.
    const bool by_x = width_ >= height_;
    const double lu = by_x ? width_ : height_, lv = by_x ? height_ : width_;
    nu_ = std::max(1L, static_cast<long>(lu / c));
    nv_ = std::max(1L, static_cast<long>(lv / c));
    const double iu = static_cast<double>(nu_) / lu, iv = static_cast<double>(nv_) / lv;
    cps_ = (nu_ + kStrips - 1) / kStrips;
    const long strips = (nu_ + cps_ - 1) / cps_;
    const long cells = nu_ * nv_;
    // Cell (u, v) of strip u / cps is numbered strip by strip, row by row within a strip.
    key_.resize(cells);
    for (long v = 0; v < nv_; ++v)
      for (long u = 0; u < nu_; ++u) {
        const long st = u / cps_, wide = std::min(cps_, nu_ - st * cps_);
        key_[v * nu_ + u] = static_cast<std::int32_t>(st * cps_ * nv_ + v * wide + u - st * cps_);
      }
    start_.assign(cells + 1, 0);
    key_of_.resize(n);
    for (long k = 0; k < n; ++k) {
      const double pu = by_x ? d_[k].x : d_[k].y, pv = by_x ? d_[k].y : d_[k].x;
      const long u = std::clamp(static_cast<long>(pu * iu), 0L, nu_ - 1);
      const long v = std::clamp(static_cast<long>(pv * iv), 0L, nv_ - 1);
      key_of_[k] = key_[v * nu_ + u];
      ++start_[key_of_[k] + 1];
    }
    for (long q = 0; q < cells; ++q)
      start_[q + 1] += start_[q];
    fill_.assign(start_.begin(), start_.end() - 1);
    order_.resize(n);
    for (long k = 0; k < n; ++k)
      order_[fill_[key_of_[k]]++] = static_cast<std::int32_t>(k);
    d_tmp_.resize(n);
    r_tmp_.resize(n);
    id_tmp_.resize(n);
    for (long k = 0; k < n; ++k) {
      d_tmp_[k] = d_[order_[k]];
      r_tmp_[k] = r0_[order_[k]];
      id_tmp_[k] = id_[order_[k]];
    }
    d_.swap(d_tmp_);
    r0_.swap(r_tmp_);
    id_.swap(id_tmp_);
    strip_begin_.resize(strips + 1);
    for (long st = 0; st <= strips; ++st)
      strip_begin_[st] = static_cast<std::int32_t>(start_[std::min(cells, st * cps_ * nv_)]);
  }

  void list_pairs() {
    const long n = size(), strips = static_cast<long>(strip_begin_.size()) - 1;
    pstart_.assign(n + 1, 0);
    strip_pairs_.resize(strips);
    // Each strip lists its own pairs; concatenated in strip order, the list is the same for any
    // number of threads.
#pragma omp parallel for schedule(dynamic, 1) if (n >= parallel_min)
    for (long st = 0; st < strips; ++st) {
      std::vector<std::int32_t>& out = strip_pairs_[st];
      out.clear();
      const long u0 = st * cps_, u1 = std::min(nu_, u0 + cps_);
      for (long v = 0; v < nv_; ++v)
        for (long u = u0; u < u1; ++u) {
          const long own = key_[v * nu_ + u];
          // The neighbour cells numbered after this one: their disks all come later.
          std::int64_t lo[8], hi[8];
          int nb = 0;
          for (long vv = std::max(0L, v - 1); vv <= std::min(nv_ - 1, v + 1); ++vv)
            for (long uu = std::max(0L, u - 1); uu <= std::min(nu_ - 1, u + 1); ++uu) {
              const long q = key_[vv * nu_ + uu];
              if (q > own && start_[q] < start_[q + 1]) {
                lo[nb] = start_[q];
                hi[nb++] = start_[q + 1];
              }
            }
          for (std::int64_t i = start_[own]; i < start_[own + 1]; ++i) {
            const Disk a = d_[i];
            const std::size_t before = out.size();
            auto test = [&](std::int64_t m) {
              const double ex = a.x - d_[m].x, ey = a.y - d_[m].y;
              const double reach = a.r + d_[m].r + skin_;
              if (ex * ex + ey * ey < reach * reach) out.push_back(static_cast<std::int32_t>(m));
            };
            for (std::int64_t m = i + 1; m < start_[own + 1]; ++m)
              test(m);
            for (int b = 0; b < nb; ++b)
              for (std::int64_t m = lo[b]; m < hi[b]; ++m)
                test(m);
            pstart_[i + 1] = static_cast<std::int64_t>(out.size() - before);
          }
        }
    }
    for (long k = 0; k < n; ++k)
      pstart_[k + 1] += pstart_[k];
    pj_.resize(pstart_[n]);
#pragma omp parallel for schedule(dynamic, 1) if (n >= parallel_min)
    for (long st = 0; st < strips; ++st)
      std::copy(strip_pairs_[st].begin(), strip_pairs_[st].end(),
                pj_.begin() + pstart_[strip_begin_[st]]);
    xb_.resize(n);
    yb_.resize(n);
    for (long k = 0; k < n; ++k) {
      xb_[k] = d_[k].x;
      yb_[k] = d_[k].y;
    }
  }

  double width_, height_, rmax_;
  std::vector<Disk> d_;
  std::vector<double> r0_;       // full-size radii
  std::vector<std::int32_t> id_; // the draw order of each disk
  std::vector<std::int64_t> pstart_;
  std::vector<std::int32_t> pj_; // the pairs of i: pj_[pstart_[i], pstart_[i + 1])
  std::vector<std::int32_t> strip_begin_;
  std::vector<double> xb_, yb_; // positions when the list was built
  double s_built_ = 0, skin_ = 0;
  long nu_ = 1, nv_ = 1, cps_ = 1; // cells along and across the strips, cells per strip
  // Scratch kept between rebuilds.
  std::vector<std::int64_t> start_, fill_;
  std::vector<std::int32_t> key_, key_of_, order_, id_tmp_;
  std::vector<std::vector<std::int32_t>> strip_pairs_;
  std::vector<Disk> d_tmp_;
  std::vector<double> r_tmp_;
};

/// Centres at random but stratified by area: rows about one disk high, each cut into slots as
/// wide as their disk's share of the row's area, one disk uniform in each slot. A uniform draw
/// leaves clusters denser than the target by tens of percent, which jam long before the rest;
/// this way the density is even from the start at every scale above a row. Every centre lies at
/// least its full radius inside the box.
std::vector<Disk> stratified_centres(const std::vector<double>& r, double width, double height,
                                     std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const std::size_t n = r.size();
  double total = 0;
  for (double v : r)
    total += v * v;
  const long rows = std::max(1L, std::lround(std::sqrt(static_cast<double>(n) * height / width)));
  const double row_h = height / static_cast<double>(rows);
  const double per_row = total / static_cast<double>(rows);
  std::vector<Disk> d(n);
  double before = 0; // sum of r^2 of the disks already placed
  for (std::size_t k = 0; k < n; ++k) {
    const double a0 = before / per_row, a1 = (before + r[k] * r[k]) / per_row;
    before += r[k] * r[k];
    // A slot across a row's end stays in the row holding its middle.
    const long row = std::min(rows - 1, static_cast<long>(0.5 * (a0 + a1)));
    const double u0 = std::clamp(a0 - static_cast<double>(row), 0.0, 1.0);
    const double u1 = std::clamp(a1 - static_cast<double>(row), 0.0, 1.0);
    const double u = u0 + (u1 - u0) * U(rng);
    const double v = static_cast<double>(row) + U(rng);
    d[k].x = std::clamp(u * width, r[k], width - r[k]);
    d[k].y = std::clamp(v * row_h, r[k], height - r[k]);
  }
  return d;
}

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
  std::vector<double> r;
  for (double area = 0; area < target_area;) {
    r.push_back(rmin + (rmax - rmin) * U(rng));
    area += std::numbers::pi * r.back() * r.back();
  }
  const std::size_t n = r.size();
  if (n < 2) throw std::invalid_argument("random packing: the box holds fewer than 2 disks");
  Relaxer relaxer(width, height, rmax, stratified_centres(r, width, height, rng), r);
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
  const std::vector<Disk> d = relaxer.disks();
  Particles p;
  p.reserve(n);
  for (std::size_t k = 0; k < n; ++k)
    p.add(d[k].x, d[k].y, r[k], density);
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
