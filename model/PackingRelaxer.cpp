#include "model/PackingRelaxer.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace bdem {
namespace {

// Below this many disks a rank sweeps on one thread: a sweep of a small box is shorter than the
// barriers between its colours, and with more threads than free cores (ctest -j, another job)
// every barrier waits for a time slice. Same packing either way (the strips do not change).
constexpr long parallel_min = 20000;
constexpr long kStrips = 32; // fixed by geometry, never by the thread or rank count
constexpr int kFields = 5;   // a migrating disk: x, y, r, r0, id

} // namespace

PackingRelaxer::PackingRelaxer(double width, double height, double rmax, std::int64_t total,
                               std::vector<Disk> d, std::vector<double> r0,
                               std::vector<std::int64_t> id, Exchange& ex)
    : width_(width), height_(height), rmax_(rmax), total_(total), ex_(ex), d_(std::move(d)),
      r0_(std::move(r0)), id_(std::move(id)), owned_(d_.size()) {}

void PackingRelaxer::scale(double s) {
  const long n = static_cast<long>(owned_);
#pragma omp parallel for schedule(static) if (n >= parallel_min)
  for (long k = 0; k < n; ++k) {
    Disk& q = d_[k];
    q.r = s * r0_[k];
    q.x = std::clamp(q.x, q.r, width_ - q.r);
    q.y = std::clamp(q.y, q.r, height_ - q.r);
  }
}

bool PackingRelaxer::stale(double s) {
  if (!built_) return true; // the same on every rank: rebuilds are collective
  const long n = static_cast<long>(owned_);
  double d2 = 0;
#pragma omp parallel for reduction(max : d2) schedule(static) if (n >= parallel_min)
  for (long k = 0; k < n; ++k) {
    const double ex = d_[k].x - xb_[k], ey = d_[k].y - yb_[k];
    d2 = std::max(d2, ex * ex + ey * ey);
  }
  d2 = ex_.max(d2);
  return std::sqrt(d2) + (s - s_built_) * rmax_ >= 0.5 * skin_;
}

void PackingRelaxer::rebuild(double s, double skin) {
  skin_ = skin;
  s_built_ = s;
  set_geometry(s);
  migrate();
  sort_into_cells();
  exchange_halo_column();
  list_pairs();
  built_ = true;
}

void PackingRelaxer::set_geometry(double s) {
  // Cells no smaller than the mean area per disk keep the tables O(n) for sparse packings.
  const double c =
      std::max(2 * s * rmax_ + skin_, std::sqrt(width_ * height_ / static_cast<double>(total_)));
  // u runs along the longer side, which the strips cut.
  by_x_ = width_ >= height_;
  const double lu = by_x_ ? width_ : height_, lv = by_x_ ? height_ : width_;
  nu_ = std::max(1L, static_cast<long>(lu / c));
  nv_ = std::max(1L, static_cast<long>(lv / c));
  cps_ = (nu_ + kStrips - 1) / kStrips;
  strips_ = (nu_ + cps_ - 1) / cps_;
  const int ranks = ex_.ranks(), rank = ex_.rank();
  owner_.assign(strips_, 0);
  for (int q = 0; q < ranks; ++q)
    for (long st = strips_ * q / ranks; st < strips_ * (q + 1) / ranks; ++st)
      owner_[st] = q;
  sa_ = strips_ * rank / ranks;
  sb_ = strips_ * (rank + 1) / ranks;
  u_lo_ = std::min(nu_, sa_ * cps_);
  u_hi_ = std::min(nu_, sb_ * cps_);
  const bool holds = sa_ < sb_;
  left_ = holds && sa_ > 0 ? owner_[sa_ - 1] : -1;
  right_ = holds && sb_ < strips_ ? owner_[sb_] : -1;
  own_cells_ = (u_hi_ - u_lo_) * nv_;
}

long PackingRelaxer::key(long u, long v) const {
  if (u >= u_lo_ && u < u_hi_) {
    // Cell (u, v) of strip u / cps is numbered strip by strip, row by row within a strip.
    const long st = u / cps_, wide = std::min(cps_, nu_ - st * cps_);
    return st * cps_ * nv_ + v * wide + u - st * cps_ - sa_ * cps_ * nv_;
  }
  if (u == u_hi_ && right_ >= 0) return own_cells_ + v;
  return -1;
}

void PackingRelaxer::migrate() {
  if (ex_.ranks() == 1) return;
  const double lu = by_x_ ? width_ : height_;
  const double iu = static_cast<double>(nu_) / lu;
  std::vector<std::vector<double>> to(ex_.ranks());
  for (std::size_t k = 0; k < owned_; ++k) {
    const double pu = by_x_ ? d_[k].x : d_[k].y;
    const long u = std::clamp(static_cast<long>(pu * iu), 0L, nu_ - 1);
    std::vector<double>& out = to[owner_[u / cps_]];
    out.insert(out.end(), {d_[k].x, d_[k].y, d_[k].r, r0_[k], static_cast<double>(id_[k])});
  }
  const std::vector<std::vector<double>> from = ex_.alltoallv(to);
  to.clear();
  std::size_t n = 0;
  for (const auto& f : from)
    n += f.size() / kFields;
  d_.resize(n);
  r0_.resize(n);
  id_.resize(n);
  std::size_t k = 0;
  for (const auto& f : from) // rank order: the serial order
    for (std::size_t m = 0; m < f.size(); m += kFields, ++k) {
      d_[k] = {f[m], f[m + 1], f[m + 2]};
      r0_[k] = f[m + 3];
      id_[k] = static_cast<std::int64_t>(f[m + 4]);
    }
  owned_ = n;
}

void PackingRelaxer::sort_into_cells() {
  const long n = static_cast<long>(owned_);
  const double lu = by_x_ ? width_ : height_, lv = by_x_ ? height_ : width_;
  const double iu = static_cast<double>(nu_) / lu, iv = static_cast<double>(nv_) / lv;
  start_.assign(own_cells_ + 1, 0);
  std::vector<std::int32_t> key_of(n);
  for (long k = 0; k < n; ++k) {
    const double pu = by_x_ ? d_[k].x : d_[k].y, pv = by_x_ ? d_[k].y : d_[k].x;
    const long u = std::clamp(static_cast<long>(pu * iu), 0L, nu_ - 1);
    const long v = std::clamp(static_cast<long>(pv * iv), 0L, nv_ - 1);
    key_of[k] = static_cast<std::int32_t>(key(u, v));
    ++start_[key_of[k] + 1];
  }
  for (long q = 0; q < own_cells_; ++q)
    start_[q + 1] += start_[q];
  std::vector<std::int64_t> fill(start_.begin(), start_.end() - 1);
  std::vector<std::int32_t> order(n);
  for (long k = 0; k < n; ++k)
    order[fill[key_of[k]]++] = static_cast<std::int32_t>(k);
  std::vector<Disk> d(n);
  std::vector<double> r0(n);
  std::vector<std::int64_t> id(n);
  for (long k = 0; k < n; ++k) {
    d[k] = d_[order[k]];
    r0[k] = r0_[order[k]];
    id[k] = id_[order[k]];
  }
  d_.swap(d);
  r0_.swap(r0);
  id_.swap(id);
  const long nls = sb_ - sa_;
  strip_begin_.resize(nls + 1);
  for (long ls = 0; ls <= nls; ++ls)
    strip_begin_[ls] = static_cast<std::int32_t>(start_[std::min(own_cells_, ls * cps_ * nv_)]);
}

std::vector<double> PackingRelaxer::pack_first_column(bool with_radius) const {
  std::vector<double> out;
  out.reserve(first_column_.size() * (with_radius ? 3 : 2));
  for (std::int32_t k : first_column_) {
    out.push_back(d_[k].x);
    out.push_back(d_[k].y);
    if (with_radius) out.push_back(d_[k].r);
  }
  return out;
}

void PackingRelaxer::exchange_halo_column() {
  first_column_.clear();
  std::vector<double> counts;
  if (left_ >= 0) {
    for (long v = 0; v < nv_; ++v) {
      const long c = key(u_lo_, v);
      counts.push_back(static_cast<double>(start_[c + 1] - start_[c]));
      for (std::int64_t k = start_[c]; k < start_[c + 1]; ++k)
        first_column_.push_back(static_cast<std::int32_t>(k));
    }
  }
  std::vector<double> out = counts;
  const std::vector<double> disks = pack_first_column(true);
  out.insert(out.end(), disks.begin(), disks.end());
  const std::vector<double> in = ex_.sendrecv(left_, out, right_);
  d_.resize(owned_);
  if (right_ < 0) return;
  start_.resize(own_cells_ + nv_ + 1);
  for (long v = 0; v < nv_; ++v)
    start_[own_cells_ + v + 1] = start_[own_cells_ + v] + static_cast<std::int64_t>(in[v]);
  for (std::size_t m = nv_; m < in.size(); m += 3)
    d_.push_back({in[m], in[m + 1], in[m + 2]});
}

void PackingRelaxer::list_pairs() {
  const long n = static_cast<long>(owned_), nls = sb_ - sa_;
  pstart_.assign(n + 1, 0);
  strip_pairs_.resize(nls);
  // Each strip lists its own pairs; concatenated in strip order, the list is the same for any
  // number of threads.
#pragma omp parallel for schedule(dynamic, 1) if (n >= parallel_min)
  for (long ls = 0; ls < nls; ++ls) {
    std::vector<std::int32_t>& out = strip_pairs_[ls];
    out.clear();
    const long u0 = (sa_ + ls) * cps_, u1 = std::min(nu_, u0 + cps_);
    for (long v = 0; v < nv_; ++v)
      for (long u = u0; u < u1; ++u) {
        const long own = key(u, v);
        // The neighbour cells numbered after this one: their disks all come later.
        std::int64_t lo[8], hi[8];
        int nb = 0;
        for (long vv = std::max(0L, v - 1); vv <= std::min(nv_ - 1, v + 1); ++vv)
          for (long uu = std::max(0L, u - 1); uu <= std::min(nu_ - 1, u + 1); ++uu) {
            const long q = key(uu, vv);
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
  for (long ls = 0; ls < nls; ++ls)
    std::copy(strip_pairs_[ls].begin(), strip_pairs_[ls].end(),
              pj_.begin() + pstart_[strip_begin_[ls]]);
  xb_.resize(n);
  yb_.resize(n);
  for (long k = 0; k < n; ++k) {
    xb_[k] = d_[k].x;
    yb_[k] = d_[k].y;
  }
}

double PackingRelaxer::sweep(double omega, double cap) {
  double worst = 0;
  const long nls = sb_ - sa_;
  const bool parallel = static_cast<long>(owned_) >= parallel_min;
  for (long colour = 0; colour < 2; ++colour) {
    // The left rank sweeps its last strip now and needs this rank's first column; or this rank
    // sweeps its last strip and needs the right rank's.
    const bool give = left_ >= 0 && (sa_ - 1) % 2 == colour;
    const bool take = right_ >= 0 && (sb_ - 1) % 2 == colour;
    {
      const std::vector<double> in =
          ex_.sendrecv(give ? left_ : -1, give ? pack_first_column(true) : std::vector<double>{},
                       take ? right_ : -1);
      for (std::size_t m = 0; 3 * m < in.size(); ++m)
        d_[owned_ + m] = {in[3 * m], in[3 * m + 1], in[3 * m + 2]};
    }
    const long first = (colour - sa_ % 2 + 2) % 2;
#pragma omp parallel for reduction(max : worst) schedule(dynamic, 1) if (parallel)
    for (long ls = first; ls < nls; ls += 2)
      worst = std::max(worst, sweep_strip(ls, omega, cap));
    {
      std::vector<double> out;
      if (take)
        for (std::size_t k = owned_; k < d_.size(); ++k)
          out.push_back(d_[k].x), out.push_back(d_[k].y);
      const std::vector<double> in = ex_.sendrecv(take ? right_ : -1, out, give ? left_ : -1);
      for (std::size_t m = 0; 2 * m < in.size(); ++m) {
        d_[first_column_[m]].x = in[2 * m];
        d_[first_column_[m]].y = in[2 * m + 1];
      }
    }
  }
  return ex_.max(worst);
}

double PackingRelaxer::sweep_strip(long ls, double omega, double cap) {
  double worst = 0;
  const double w = width_, h = height_;
  for (long i = strip_begin_[ls]; i < strip_begin_[ls + 1]; ++i) {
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

} // namespace bdem
