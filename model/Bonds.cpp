#include "model/Bonds.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bdem {

namespace {

// Eq. 12 among spheres: the same rule over x, y and z, on a 3D cell grid (cells at least a
// pair's reach wide, about 4 per sphere at most), bonds sorted by (i, j), nz filled.
Bonds find_bonds_3d(const Particles& p, double dgap) {
  Bonds b;
  const std::size_t n = p.size();
  if (n < 2) return b;
  double lo[3] = {p.x[0], p.y[0], p.z[0]}, hi[3] = {lo[0], lo[1], lo[2]};
  const auto coord = [&](std::size_t k, int a) {
    return a == 0 ? p.x[k] : a == 1 ? p.y[k] : p.z[k];
  };
  for (std::size_t k = 0; k < n; ++k)
    for (int a = 0; a < 3; ++a)
      lo[a] = std::min(lo[a], coord(k, a)), hi[a] = std::max(hi[a], coord(k, a));
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  const double reach = 2 * rmax + std::max(dgap, 0.0);
  if (!(reach > 0)) throw std::invalid_argument("find_bonds: radii must be positive");
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double cell = std::max(reach, span / std::cbrt(4.0 * static_cast<double>(n)));
  long nc[3];
  for (int a = 0; a < 3; ++a)
    nc[a] = static_cast<long>(std::floor((hi[a] - lo[a]) / cell)) + 1;
  const auto cell_of = [&](std::size_t k, long(&c)[3]) {
    for (int a = 0; a < 3; ++a)
      c[a] = std::min(nc[a] - 1, static_cast<long>((coord(k, a) - lo[a]) / cell));
  };
  std::vector<long> start(static_cast<std::size_t>(nc[0] * nc[1] * nc[2] + 1), 0);
  std::vector<long> cell_id(n);
  for (std::size_t k = 0; k < n; ++k) {
    long c[3];
    cell_of(k, c);
    cell_id[k] = (c[2] * nc[1] + c[1]) * nc[0] + c[0];
    ++start[static_cast<std::size_t>(cell_id[k]) + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c)
    start[c] += start[c - 1];
  std::vector<std::int32_t> members(n);
  {
    std::vector<long> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
      members[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_id[k])]++)] =
          static_cast<std::int32_t>(k);
  }
  std::vector<std::int32_t> found;
  for (std::size_t a = 0; a < n; ++a) {
    long c[3];
    cell_of(a, c);
    found.clear();
    for (long zz = std::max(0L, c[2] - 1); zz <= std::min(nc[2] - 1, c[2] + 1); ++zz)
      for (long yy = std::max(0L, c[1] - 1); yy <= std::min(nc[1] - 1, c[1] + 1); ++yy)
        for (long xx = std::max(0L, c[0] - 1); xx <= std::min(nc[0] - 1, c[0] + 1); ++xx) {
          const auto id = static_cast<std::size_t>((zz * nc[1] + yy) * nc[0] + xx);
          for (long m = start[id]; m < start[id + 1]; ++m) {
            const auto q = members[static_cast<std::size_t>(m)];
            if (static_cast<std::size_t>(q) <= a) continue;
            const double dx = p.x[q] - p.x[a], dy = p.y[q] - p.y[a], dz = p.z[q] - p.z[a];
            const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
            if (l - p.radius[a] - p.radius[q] < dgap) found.push_back(q);
          }
        }
    std::sort(found.begin(), found.end());
    for (auto q : found) {
      const double dx = p.x[q] - p.x[a], dy = p.y[q] - p.y[a], dz = p.z[q] - p.z[a];
      const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
      if (!(l > 0))
        throw std::invalid_argument("find_bonds: particles " + std::to_string(a) + " and " +
                                    std::to_string(q) + " have the same centre");
      b.i.push_back(static_cast<std::int32_t>(a));
      b.j.push_back(q);
      b.nx.push_back(dx / l);
      b.ny.push_back(dy / l);
      b.nz.push_back(dz / l);
      b.length.push_back(l);
      b.gap.push_back(l - p.radius[a] - p.radius[q]);
    }
  }
  return b;
}

} // namespace

Bonds find_bonds(const Particles& p, double dgap) {
  if (p.is_3d()) return find_bonds_3d(p, dgap);
  Bonds b;
  const std::size_t n = p.size();
  if (n < 2) return b;
  const Bounds box = disk_bounds(p);
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  // Cells at least a pair's reach wide, and no more than about 4 per disk however spread the
  // disks are (a fragment flown far in an explicit run would otherwise ask for a huge grid).
  const double reach = 2 * rmax + std::max(dgap, 0.0);
  if (!(reach > 0)) throw std::invalid_argument("find_bonds: radii must be positive");
  const double span = std::max(box.width(), box.height());
  const double cell = std::max(reach, span / std::sqrt(4.0 * static_cast<double>(n)));
  const auto nxc = static_cast<long>(std::floor(box.width() / cell)) + 1;
  const auto nyc = static_cast<long>(std::floor(box.height() / cell)) + 1;
  auto cell_of = [&](std::size_t k, long& cx, long& cy) {
    cx = std::min(nxc - 1, static_cast<long>((p.x[k] - box.xmin) / cell));
    cy = std::min(nyc - 1, static_cast<long>((p.y[k] - box.ymin) / cell));
  };
  // Counting sort of particles into cells (CSR): start[c] .. start[c+1] lists the ids in cell c.
  std::vector<long> start(static_cast<std::size_t>(nxc * nyc + 1), 0);
  std::vector<long> cell_id(n);
  for (std::size_t k = 0; k < n; ++k) {
    long cx, cy;
    cell_of(k, cx, cy);
    cell_id[k] = cy * nxc + cx;
    ++start[cell_id[k] + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c)
    start[c] += start[c - 1];
  std::vector<std::int32_t> members(n);
  {
    std::vector<long> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
      members[fill[cell_id[k]]++] = static_cast<std::int32_t>(k);
  }
  b.i.reserve(3 * n);
  b.j.reserve(3 * n);
  std::vector<std::int32_t> found;
  for (std::size_t a = 0; a < n; ++a) {
    long cx, cy;
    cell_of(a, cx, cy);
    found.clear();
    for (long yy = std::max(0L, cy - 1); yy <= std::min(nyc - 1, cy + 1); ++yy)
      for (long xx = std::max(0L, cx - 1); xx <= std::min(nxc - 1, cx + 1); ++xx) {
        const long c = yy * nxc + xx;
        for (long m = start[c]; m < start[c + 1]; ++m) {
          const auto q = members[m];
          if (static_cast<std::size_t>(q) <= a) continue;
          const double dx = p.x[q] - p.x[a], dy = p.y[q] - p.y[a];
          const double l = std::sqrt(dx * dx + dy * dy);
          if (l - p.radius[a] - p.radius[q] < dgap) found.push_back(q);
        }
      }
    std::sort(found.begin(), found.end());
    for (auto q : found) {
      const double dx = p.x[q] - p.x[a], dy = p.y[q] - p.y[a];
      const double l = std::sqrt(dx * dx + dy * dy);
      if (!(l > 0))
        throw std::invalid_argument("find_bonds: particles " + std::to_string(a) + " and " +
                                    std::to_string(q) + " have the same centre");
      b.i.push_back(static_cast<std::int32_t>(a));
      b.j.push_back(q);
      b.nx.push_back(dx / l);
      b.ny.push_back(dy / l);
      b.length.push_back(l);
      b.gap.push_back(l - p.radius[a] - p.radius[q]);
    }
  }
  return b;
}

double contact_number(std::size_t particles, std::size_t bonds) {
  return particles ? 2.0 * static_cast<double>(bonds) / static_cast<double>(particles) : 0.0;
}

GapForContactNumber gap_for_contact_number(const Particles& p, double target_cn) {
  const std::size_t n = p.size();
  if (n < 2) throw std::invalid_argument("bonds.target_cn: the packing has fewer than 2 particles");
  const auto k = static_cast<std::size_t>(std::llround(target_cn * static_cast<double>(n) / 2));
  if (k == 0) throw std::invalid_argument("bonds.target_cn: asks for no bonds at all");
  double dmean = 0;
  for (double r : p.radius)
    dmean += 2 * r / static_cast<double>(n);
  // Grow the search threshold until it holds at least k + 1 pairs (the +1 decides ties).
  double g = 0.01 * dmean;
  Bonds b = find_bonds(p, g);
  for (int doubling = 0; b.size() <= k; ++doubling) {
    if (doubling > 12)
      throw std::invalid_argument("bonds.target_cn: " + std::to_string(target_cn) +
                                  " needs pairs farther apart than 40 mean diameters");
    g *= 2;
    b = find_bonds(p, g);
  }
  std::vector<double> gaps = b.gap;
  std::sort(gaps.begin(), gaps.end());
  GapTies t;
  t.pairs = gaps.size();
  t.at = gaps[k - 1];
  const double tie = gap_tie(dmean);
  t.lo = static_cast<std::size_t>(std::lower_bound(gaps.begin(), gaps.end(), t.at - tie) -
                                  gaps.begin());
  t.hi = static_cast<std::size_t>(std::upper_bound(gaps.begin(), gaps.end(), t.at + tie) -
                                  gaps.begin());
  if (t.lo > 0) t.before_lo = gaps[t.lo - 1];
  t.at_lo = gaps[t.lo];
  t.last_in = gaps[t.hi - 1];
  if (t.hi < gaps.size()) t.after_hi = gaps[t.hi];
  return choose_gap(n, k, t, g, dmean);
}

GapForContactNumber choose_gap(std::size_t n, std::size_t k, const GapTies& t, double searched,
                               double dmean) {
  const double above =
      t.hi < t.pairs ? 0.5 * (t.last_in + t.after_hi) : searched; // takes the group
  const double below = t.lo > 0 ? 0.5 * (t.before_lo + t.at_lo) : t.at - 0.01 * dmean; // leaves it
  const bool take = t.hi - k <= k - t.lo || t.lo == 0;
  const std::size_t count = take ? t.hi : t.lo;
  return {take ? above : below, contact_number(n, count)};
}

std::vector<int> bond_degree(std::size_t particles, const Bonds& b) {
  std::vector<int> deg(particles, 0);
  for (std::size_t k = 0; k < b.size(); ++k) {
    ++deg[b.i[k]];
    ++deg[b.j[k]];
  }
  return deg;
}

} // namespace bdem
