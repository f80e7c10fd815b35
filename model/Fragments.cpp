#include "model/Fragments.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace bdem {
namespace {
struct DisjointSets {
  std::vector<std::size_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) {
    std::iota(parent.begin(), parent.end(), std::size_t{0});
  }
  std::size_t find(std::size_t a) {
    while (parent[a] != a)
      a = parent[a] = parent[parent[a]]; // path halving
    return a;
  }
  void join(std::size_t a, std::size_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};
} // namespace

FragmentStats find_fragments(const Particles& p, const Bonds& b,
                             const std::vector<BondBreak>& broken) {
  return find_fragments(p, b, broken, {}, DofLayout::disk2d());
}

FragmentStats find_fragments(const Particles& p, const Bonds& b,
                             const std::vector<BondBreak>& broken, const std::vector<double>& u,
                             const DofLayout& L) {
  const std::size_t n = p.size();
  const auto nc = static_cast<std::size_t>(L.components);
  const int ax = L.translation(0), ay = L.translation(1);
  if (broken.size() != b.size())
    throw std::invalid_argument("find_fragments: one broken flag per bond");
  if (!u.empty() && (u.size() != nc * n || ax < 0 || ay < 0))
    throw std::invalid_argument("find_fragments: u is not a full vector of the layout (" +
                                std::to_string(L.components) + " components per disk)");
  FragmentStats s;
  DisjointSets sets(n);
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (broken[k] == BondBreak::none) {
      sets.join(static_cast<std::size_t>(b.i[k]), static_cast<std::size_t>(b.j[k]));
    } else {
      ++s.broken;
      s.fracture_length += 2 * std::min(p.radius[b.i[k]], p.radius[b.j[k]]);
    }
  }
  // Area, centroid and second moments per root (each disk adds its own pi R^4 / 4 about its
  // centre).
  std::vector<int> index(n, -1);
  struct Sums {
    double area = 0, ax = 0, ay = 0, axx = 0, axy = 0, ayy = 0;
    std::size_t disks = 0;
  };
  std::vector<Sums> sums;
  std::vector<int> root_of(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t r = sets.find(k);
    if (index[r] < 0) index[r] = static_cast<int>(sums.size()), sums.emplace_back();
    root_of[k] = index[r];
    Sums& q = sums[index[r]];
    const double x = p.x[k] + (u.empty() ? 0.0 : u[nc * k + static_cast<std::size_t>(ax)]);
    const double y = p.y[k] + (u.empty() ? 0.0 : u[nc * k + static_cast<std::size_t>(ay)]);
    const double R = p.radius[k], a = std::numbers::pi * R * R, self = 0.25 * a * R * R;
    q.area += a, q.ax += a * x, q.ay += a * y;
    q.axx += a * x * x + self, q.ayy += a * y * y + self, q.axy += a * x * y;
    ++q.disks;
  }
  std::vector<Fragment> f(sums.size());
  for (std::size_t c = 0; c < sums.size(); ++c) {
    const Sums& q = sums[c];
    Fragment& g = f[c];
    g.disks = q.disks;
    g.area = q.area;
    g.cx = q.ax / q.area, g.cy = q.ay / q.area;
    const double ixx = q.axx - q.area * g.cx * g.cx, iyy = q.ayy - q.area * g.cy * g.cy;
    const double ixy = q.axy - q.area * g.cx * g.cy;
    const double mean = 0.5 * (ixx + iyy),
                 half = std::sqrt(0.25 * (ixx - iyy) * (ixx - iyy) + ixy * ixy);
    const double lo = mean - half, hi = mean + half;
    g.aspect_ratio = lo > 0 ? std::sqrt(hi / lo) : 1.0;
  }
  // Largest first; ties by the first disk, so the order is reproducible.
  std::vector<int> order(f.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b2) { return f[a].area > f[b2].area; });
  std::vector<int> rank(f.size());
  for (std::size_t r = 0; r < order.size(); ++r)
    rank[order[r]] = static_cast<int>(r), s.fragments.push_back(f[order[r]]);
  s.of_disk.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    s.of_disk[k] = rank[root_of[k]];
  return s;
}

} // namespace bdem
