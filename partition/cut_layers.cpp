// A rank's part with several bond layers of ghosts, for a law whose rows read beyond a bond's
// ends (the DLSM, whose shear spring reads both ends' clouds: interactions/dlsm.hpp says how
// many layers its rows and its action need), and the slabs of whole lattice planes a 3D lattice
// is cut into.
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/Model.hpp"
#include "partition/parts.hpp"

namespace bdem {

Model cut_part_layers(const Model& whole, const std::vector<std::int32_t>& owned_ids, int layers,
                      int rank, int ranks) {
  if (layers < 1) throw std::invalid_argument("cut_part_layers: at least one layer of ghosts");
  const std::size_t n = whole.particles.size();
  const Bonds& B = whole.bonds;
  // Each particle's bonded neighbours, for the breadth-first layers.
  std::vector<std::int64_t> ptr(n + 1, 0);
  for (std::size_t b = 0; b < B.size(); ++b)
    ++ptr[B.i[b] + 1], ++ptr[B.j[b] + 1];
  for (std::size_t p = 0; p < n; ++p)
    ptr[p + 1] += ptr[p];
  std::vector<std::int32_t> nbr(static_cast<std::size_t>(ptr[n]));
  {
    std::vector<std::int64_t> fill(ptr.begin(), ptr.end() - 1);
    for (std::size_t b = 0; b < B.size(); ++b)
      nbr[fill[B.i[b]]++] = B.j[b], nbr[fill[B.j[b]]++] = B.i[b];
  }
  constexpr int far = -1;
  std::vector<int> layer(n, far); // 0: owned, k: k bonds from the nearest owned particle
  std::vector<std::int32_t> front = owned_ids, next, held = owned_ids;
  std::sort(held.begin(), held.end());
  for (std::int32_t p : owned_ids)
    layer[p] = 0;
  for (int k = 1; k <= layers; ++k) {
    next.clear();
    for (std::int32_t p : front)
      for (auto e = ptr[p]; e < ptr[p + 1]; ++e)
        if (layer[nbr[e]] == far) layer[nbr[e]] = k, next.push_back(nbr[e]);
    std::sort(next.begin(), next.end());
    held.insert(held.end(), next.begin(), next.end());
    front.swap(next);
  }
  const std::size_t owned = owned_ids.size();
  std::sort(held.begin() + static_cast<std::ptrdiff_t>(owned), held.end()); // ghosts by id
  std::vector<std::int64_t> local(n, -1);
  Model part;
  Partition& P = part.part;
  part.particles.reserve(held.size());
  for (std::int32_t g : held) {
    local[g] = static_cast<std::int64_t>(P.global_id.size());
    P.global_id.push_back(g);
    part.particles.copy_from(whole.particles, static_cast<std::size_t>(g));
  }
  // Every bond between two held particles: the clouds of the particles up to layers - 1 bonds
  // out are then whole, and the outermost layer's bonds among themselves keep its clouds
  // spanning (their values reach no owned row).
  Bonds& pb = part.bonds;
  const bool three_d = B.nz.size() == B.size() && B.size() > 0;
  for (std::size_t b = 0; b < B.size(); ++b) {
    if (local[B.i[b]] < 0 || local[B.j[b]] < 0) continue;
    pb.i.push_back(static_cast<std::int32_t>(local[B.i[b]]));
    pb.j.push_back(static_cast<std::int32_t>(local[B.j[b]]));
    pb.nx.push_back(B.nx[b]), pb.ny.push_back(B.ny[b]);
    if (three_d) pb.nz.push_back(B.nz[b]);
    pb.length.push_back(B.length[b]), pb.gap.push_back(B.gap[b]);
  }
  for (const WallContact& c : whole.wall_contacts)
    if (layer[c.particle] == 0)
      part.wall_contacts.push_back({c.wall, static_cast<int>(local[c.particle])});
  part.walls = whole.walls;
  part.law = whole.law;
  part.layout = whole.layout;
  part.gravity = whole.gravity;
  part.bond_gap = whole.bond_gap;
  part.rattlers_removed = whole.rattlers_removed;
  part.floppy_removed = whole.floppy_removed;
  P.owned = owned;
  P.particles = static_cast<std::int64_t>(n);
  P.bonds = static_cast<std::int64_t>(B.size());
  P.bounds = disk_bounds(whole.particles);
  P.rank = rank;
  P.ranks = ranks;
  P.halo_layers = layers;
  return part;
}

std::vector<std::int32_t> lattice_slab(const Particles& p, int rank, int ranks) {
  const std::size_t n = p.size();
  if (n == 0) throw std::invalid_argument("lattice_slab: no particles");
  const std::vector<double>* axes[3] = {&p.x, &p.y, &p.z};
  int axis = 0;
  double longest = -1;
  for (int a = 0; a < (p.is_3d() ? 3 : 2); ++a) {
    const auto [lo, hi] = std::minmax_element(axes[a]->begin(), axes[a]->end());
    if (*hi - *lo > longest) longest = *hi - *lo, axis = a;
  }
  const std::vector<double>& c = *axes[axis];
  // A lattice's planes share their coordinate to the bit (the same expression makes them).
  std::vector<double> planes(c.begin(), c.end());
  std::sort(planes.begin(), planes.end());
  planes.erase(std::unique(planes.begin(), planes.end()), planes.end());
  const std::size_t np = planes.size();
  if (np < static_cast<std::size_t>(ranks))
    throw std::invalid_argument(
        "the 3D lattice is cut into slabs of whole lattice planes across its longest axis, which "
        "has " +
        std::to_string(np) + " planes: at most that many ranks (mpirun -n " +
        std::to_string(ranks) + ")");
  const double lo = planes[np * static_cast<std::size_t>(rank) / ranks];
  const std::size_t end = np * static_cast<std::size_t>(rank + 1) / ranks;
  std::vector<std::int32_t> mine;
  for (std::size_t k = 0; k < n; ++k)
    if (c[k] >= lo && (end == np || c[k] < planes[end]))
      mine.push_back(static_cast<std::int32_t>(k));
  return mine;
}

} // namespace bdem
