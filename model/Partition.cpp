#include "model/Partition.hpp"

#include <algorithm>

#include "model/Model.hpp"
#include "model/spatial_order.hpp"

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
    part.particles.x.push_back(W.x[g]);
    part.particles.y.push_back(W.y[g]);
    part.particles.radius.push_back(W.radius[g]);
    part.particles.mass.push_back(W.mass[g]);
    part.particles.inertia.push_back(W.inertia[g]);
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

} // namespace bdem
