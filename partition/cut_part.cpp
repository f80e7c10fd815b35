#include "partition/parts.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "model/Model.hpp"
#include "model/TrianglePacking.hpp"
#include "model/spatial_order.hpp"
#include "partition/BlockGrid.hpp"

namespace bdem {

Model cut_part(const Model& whole, int rank, int ranks) {
  const std::size_t n = whole.particles.size();
  const std::vector<std::int32_t> order = hilbert_order(whole.particles);
  const std::size_t t0 = n * rank / ranks, t1 = n * (rank + 1) / ranks;
  constexpr std::int64_t absent = -1;
  std::vector<std::int64_t> local(n, absent); // global id -> local index
  Model part;
  Partition& P = part.part;
  for (std::size_t t = t0; t < t1; ++t) {
    local[order[t]] = static_cast<std::int64_t>(P.global_id.size());
    P.global_id.push_back(order[t]);
  }
  P.owned = P.global_id.size();
  const auto owned = [&](std::int64_t g) {
    return local[g] != absent && static_cast<std::size_t>(local[g]) < P.owned;
  };
  std::vector<std::int64_t> ghosts;
  const Bonds& B = whole.bonds;
  for (std::size_t b = 0; b < B.size(); ++b) {
    const bool oi = owned(B.i[b]), oj = owned(B.j[b]);
    if (oi && !oj) ghosts.push_back(B.j[b]);
    if (oj && !oi) ghosts.push_back(B.i[b]);
  }
  std::sort(ghosts.begin(), ghosts.end());
  ghosts.erase(std::unique(ghosts.begin(), ghosts.end()), ghosts.end());
  for (std::int64_t g : ghosts) {
    local[g] = static_cast<std::int64_t>(P.global_id.size());
    P.global_id.push_back(g);
  }
  const Particles& W = whole.particles;
  part.particles.reserve(P.global_id.size());
  for (std::int64_t g : P.global_id) {
    part.particles.copy_from(W, static_cast<std::size_t>(g));
  }
  for (std::size_t b = 0; b < B.size(); ++b) {
    if (!owned(B.i[b]) && !owned(B.j[b])) continue;
    Bonds& pb = part.bonds;
    pb.i.push_back(static_cast<std::int32_t>(local[B.i[b]]));
    pb.j.push_back(static_cast<std::int32_t>(local[B.j[b]]));
    pb.nx.push_back(B.nx[b]), pb.ny.push_back(B.ny[b]);
    pb.length.push_back(B.length[b]), pb.gap.push_back(B.gap[b]);
  }
  for (const WallContact& c : whole.wall_contacts)
    if (owned(c.particle))
      part.wall_contacts.push_back({c.wall, static_cast<int>(local[c.particle])});
  part.walls = whole.walls;
  part.law = whole.law;
  part.layout = whole.layout;
  part.bond_gap = whole.bond_gap;
  part.rattlers_removed = whole.rattlers_removed;
  part.floppy_removed = whole.floppy_removed;
  P.particles = static_cast<std::int64_t>(n);
  P.bonds = static_cast<std::int64_t>(B.size());
  P.bounds = disk_bounds(W);
  P.rank = rank;
  P.ranks = ranks;
  return part;
}

std::pair<int, int> block_grid(int ranks, double width, double height) {
  int best = 1;
  double mismatch = INFINITY;
  for (int px = 1; px <= ranks; ++px) {
    if (ranks % px) continue;
    const double m = std::abs(std::log((width / px) / (height / (ranks / px))));
    if (m < mismatch - 1e-12) mismatch = m, best = px;
  }
  return {best, ranks / best};
}

Model part_from_candidates(const Particles& cand, const std::vector<std::int64_t>& ids,
                           std::size_t owned, double dgap) {
  const Bonds found = find_bonds(cand, dgap);
  std::vector<std::int64_t> local(cand.size(), -1);
  for (std::size_t k = 0; k < owned; ++k)
    local[k] = static_cast<std::int64_t>(k);
  std::vector<std::size_t> ghosts;
  for (std::size_t b = 0; b < found.size(); ++b) {
    const std::size_t i = found.i[b], j = found.j[b];
    if (i >= owned && j >= owned) continue;
    for (std::size_t k : {i, j})
      if (local[k] < 0) local[k] = -2, ghosts.push_back(k);
  }
  std::sort(ghosts.begin(), ghosts.end()); // whole-id order (the candidates are in it)
  Model part;
  Partition& P = part.part;
  std::vector<std::size_t> from(owned);
  std::iota(from.begin(), from.end(), std::size_t{0});
  from.insert(from.end(), ghosts.begin(), ghosts.end());
  for (std::size_t k : from) {
    local[k] = static_cast<std::int64_t>(P.global_id.size());
    P.global_id.push_back(ids[k]);
    part.particles.copy_from(cand, k);
  }
  Bonds& pb = part.bonds;
  for (std::size_t b = 0; b < found.size(); ++b) {
    std::size_t i = found.i[b], j = found.j[b];
    if (i >= owned && j >= owned) continue;
    double nx = found.nx[b], ny = found.ny[b];
    if (ids[i] > ids[j]) std::swap(i, j), nx = -nx, ny = -ny;
    pb.i.push_back(static_cast<std::int32_t>(local[i]));
    pb.j.push_back(static_cast<std::int32_t>(local[j]));
    pb.nx.push_back(nx), pb.ny.push_back(ny);
    pb.length.push_back(found.length[b]), pb.gap.push_back(found.gap[b]);
    if (static_cast<std::size_t>(local[i]) < owned) ++P.bonds;
  }
  P.owned = owned;
  part.bond_gap = dgap;
  return part;
}

Model lattice_part(const TrianglePacking& t, double dgap, int rank, int ranks) {
  if (t.n < 2 || t.rows < 1)
    throw std::invalid_argument("triangle packing needs N >= 2 and rows >= 1");
  const double d = t.diameter, dy = d * std::sqrt(3.0) / 2, W = t.width();
  const auto [px, py] = block_grid(ranks, W, t.height());
  const int bx = rank % px, by = rank / px;
  const int r0 = static_cast<int>(static_cast<long long>(t.rows) * by / py);
  const int r1 = static_cast<int>(static_cast<long long>(t.rows) * (by + 1) / py);
  const double x0 = W * bx / px, x1 = W * (bx + 1) / px;
  const auto column_block = [&](double x) {
    return std::min(px - 1, static_cast<int>(x / W * px));
  };
  // A bond spans at most d + dgap between centres: that far around the block is the halo.
  const double reach = d + std::max(dgap, 0.0);
  const int halo_rows = static_cast<int>(std::ceil(reach / dy)) + 1;
  const auto first_id = [&](long long r) { return (r / 2) * (2LL * t.n - 1) + (r % 2) * t.n; };

  Particles owned_p, halo_p;
  std::vector<std::int64_t> owned_id, halo_id;
  for (int r = std::max(0, r0 - halo_rows); r < std::min(t.rows, r1 + halo_rows); ++r) {
    const bool even = r % 2 == 0;
    const int count = even ? t.n : t.n - 1;
    const double xs = even ? d / 2 : d, y = d / 2 + r * dy;
    const int c0 = std::max(0, static_cast<int>(std::floor((x0 - reach - xs) / d)));
    const int c1 = std::min(count, static_cast<int>(std::ceil((x1 + reach - xs) / d)) + 1);
    for (int c = c0; c < c1; ++c) {
      const double x = xs + c * d;
      const bool owned = r >= r0 && r < r1 && column_block(x) == bx;
      (owned ? owned_p : halo_p).add(x, y, d / 2, t.density);
      (owned ? owned_id : halo_id).push_back(first_id(r) + c);
    }
  }
  for (auto [to, from] :
       {std::pair{&owned_p.x, &halo_p.x}, std::pair{&owned_p.y, &halo_p.y},
        std::pair{&owned_p.radius, &halo_p.radius}, std::pair{&owned_p.mass, &halo_p.mass},
        std::pair{&owned_p.inertia, &halo_p.inertia}})
    to->insert(to->end(), from->begin(), from->end());
  owned_id.insert(owned_id.end(), halo_id.begin(), halo_id.end());
  Model part = part_from_candidates(owned_p, owned_id, owned_id.size() - halo_id.size(), dgap);
  Partition& P = part.part;
  P.particles = first_id(t.rows);
  P.bounds = {0.0, W, 0.0, t.height()};
  P.rank = rank;
  P.ranks = ranks;
  return part;
}

Model particles_part(const Particles& whole, double dgap, int rank, int ranks) {
  const std::size_t n = whole.size();
  if (n == 0) throw std::invalid_argument("no particles to distribute");
  const Bounds b = disk_bounds(whole);
  const double rmax = *std::max_element(whole.radius.begin(), whole.radius.end());
  // A bond spans at most 2 Rmax + dgap between centres: that far around the block is the halo.
  const BlockGrid grid = BlockGrid::over(b, ranks, 2 * rmax + std::max(dgap, 0.0));
  std::vector<std::int64_t> mine, near;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = whole.x[k], y = whole.y[k];
    if (grid.owner(x, y) == rank)
      mine.push_back(static_cast<std::int64_t>(k));
    else if (grid.near(rank, x, y))
      near.push_back(static_cast<std::int64_t>(k));
  }
  const std::size_t owned = mine.size();
  mine.insert(mine.end(), near.begin(), near.end());
  Particles cand;
  cand.reserve(mine.size());
  for (std::int64_t k : mine) {
    cand.copy_from(whole, static_cast<std::size_t>(k));
  }
  Model part = part_from_candidates(cand, mine, owned, dgap);
  Partition& P = part.part;
  P.particles = static_cast<std::int64_t>(n);
  P.bounds = b;
  P.rank = rank;
  P.ranks = ranks;
  return part;
}

} // namespace bdem
