#include "drivers/network.hpp"

#include <algorithm>
#include <cmath>

#include "drivers/build_model.hpp"
#include "drivers/packings/PackingStyle.hpp"
#include "drivers/wall_clock.hpp"
#include "parallel/petsc_runtime.hpp"
#include "partition/parts.hpp"

namespace bdem {

Model build_network(const CaseConfig& c, GeometryCache* cache, double& t_packing, double& t_bonds) {
  auto t = Clock::now();
  Model model;
  const bool same_packing = cache && cache->packing_key == c.packing;
  if (same_packing) {
    model.particles = cache->packing;
  } else {
    model.particles = build_packing(c.packing, c.rows());
    if (cache) {
      cache->packing_key.reset(); // invalid until both parts are stored
      cache->network_key.reset();
      cache->packing = model.particles;
      cache->packing_key = c.packing;
      ++cache->packings_built;
    }
  }
  t_packing = since(t);
  t = Clock::now();
  const auto network_key =
      std::make_tuple(c.dgap(), c.bonds.target_cn, c.bonds.rattlers, c.bonds.pairs);
  if (same_packing && cache->network_key == network_key) {
    model.particles = cache->network.particles;
    model.bonds = cache->network.bonds;
    model.bond_gap = cache->network.bond_gap;
    model.rattlers_removed = cache->network.rattlers_removed;
  } else {
    form_bonds(c, model);
    if (cache) {
      cache->network = model;
      cache->network_key = network_key;
      ++cache->networks_formed;
    }
  }
  t_bonds = since(t);
  if (cache) cache->seconds += t_packing + t_bonds;
  set_bond_law(c.bonds, model);
  model.gravity = c.loads.gravity;
  return model;
}

namespace {
// bonds.rattlers on a rank's part, as connect() does on the whole model: every round drops the
// disks with fewer than two bonds (an owned disk's degree is exact here), all ranks' at once,
// until none is left; then the survivors take the ids the whole model's renumbering gives them.
void remove_rattlers_by_parts(const CaseConfig& c, Model& m) {
  Partition& P = m.part;
  std::vector<std::int64_t> gone; // whole ids, sorted
  for (;;) {
    const std::vector<int> deg = bond_degree(m.particles.size(), m.bonds);
    std::vector<double> loose;
    for (std::size_t k = 0; k < P.owned; ++k)
      if (deg[k] < 2) loose.push_back(static_cast<double>(P.global_id[k]));
    std::vector<double> all = mpi_allgatherv(loose);
    if (all.empty()) break;
    std::sort(all.begin(), all.end());
    if (c.bonds.rattlers == "error") {
      std::string ids;
      for (std::size_t k = 0; k < std::min<std::size_t>(10, all.size()); ++k)
        ids += (k ? ", " : "") + std::to_string(static_cast<long long>(all[k]));
      throw CaseError(c.file + ": bonds.rattlers = \"error\": " + std::to_string(all.size()) +
                      " particles have fewer than 2 bonds (first ids: " + ids + ")");
    }
    if (P.particles - static_cast<std::int64_t>(gone.size() + all.size()) < 2)
      throw CaseError(c.file + ": no particle keeps two bonds at this dGap");
    const auto dropped = [&](std::int64_t id) {
      return std::binary_search(all.begin(), all.end(), static_cast<double>(id));
    };
    // Keep the rest, owned first as before; their bonds with them.
    std::vector<std::int64_t> to(m.particles.size(), -1);
    Model kept;
    kept.part = P;
    kept.part.global_id.clear();
    std::size_t owned = 0;
    for (std::size_t k = 0; k < m.particles.size(); ++k) {
      if (dropped(P.global_id[k])) continue;
      to[k] = static_cast<std::int64_t>(kept.part.global_id.size());
      kept.part.global_id.push_back(P.global_id[k]);
      kept.particles.copy_from(m.particles, k);
      owned += k < P.owned;
    }
    kept.part.owned = owned;
    for (std::size_t b = 0; b < m.bonds.size(); ++b) {
      const auto i = to[m.bonds.i[b]], j = to[m.bonds.j[b]];
      if (i < 0 || j < 0) continue;
      kept.bonds.i.push_back(static_cast<std::int32_t>(i));
      kept.bonds.j.push_back(static_cast<std::int32_t>(j));
      kept.bonds.nx.push_back(m.bonds.nx[b]), kept.bonds.ny.push_back(m.bonds.ny[b]);
      kept.bonds.length.push_back(m.bonds.length[b]), kept.bonds.gap.push_back(m.bonds.gap[b]);
    }
    kept.bond_gap = m.bond_gap;
    m = std::move(kept);
    for (double id : all)
      gone.push_back(static_cast<std::int64_t>(id));
    std::sort(gone.begin(), gone.end());
  }
  if (gone.empty()) return;
  for (auto& id : m.part.global_id)
    id -= std::lower_bound(gone.begin(), gone.end(), id) - gone.begin();
  m.part.particles -= static_cast<std::int64_t>(gone.size());
  m.rattlers_removed = gone.size();
  // The specimen's bounds are those of the disks left.
  const Bounds mine = disk_bounds(m.particles);
  double ext[4] = {-mine.xmin, mine.xmax, -mine.ymin, mine.ymax};
  if (m.part.owned == 0) ext[0] = ext[1] = ext[2] = ext[3] = -INFINITY;
  mpi_max(ext, 4);
  m.part.bounds = {-ext[0], ext[1], -ext[2], ext[3]};
}
} // namespace

Model network_by_parts(const CaseConfig& c, GeometryCache* cache, double& t_packing,
                       double& t_bonds) {
  if (!c.bonds.pairs.empty())
    throw CaseError(c.file + ": bonds.pairs runs on one process (under mpirun the ranks form "
                             "their parts' bonds by Eq. 12)");
  const int rank = mpi_world_rank(), ranks = mpi_world_size();
  auto t = Clock::now();
  Model m;
  // A CN target needs the whole network's gaps: a part made with its bonds cannot have them.
  std::optional<Model> with_bonds;
  if (!c.bonds.target_cn)
    with_bonds =
        find_packing(c.packing.type).part_with_bonds(c.packing, c.rows(), c.dgap(), rank, ranks);
  if (with_bonds) {
    m = std::move(*with_bonds);
    t_packing = since(t); // the part's bonds come with it
    t = Clock::now();
    if (cache) ++cache->packings_built; // made anew for every case, never whole
  } else {
    // The disks spread over the ranks (a random packing relaxed by strips across them), then
    // each rank's block bonded: neither the packing nor its network is ever whole on a rank.
    Exchange& ex = mpi_exchange();
    PackingPiece piece;
    if (cache && cache->piece_key == c.packing) {
      piece = cache->piece;
    } else {
      piece = build_piece(c.packing, c.rows(), ex);
      if (cache) {
        cache->piece_key.reset();
        cache->piece = piece;
        cache->piece_key = c.packing;
        ++cache->packings_built;
      }
    }
    t_packing = since(t);
    t = Clock::now();
    double dgap = c.dgap();
    if (c.bonds.target_cn) {
      try {
        dgap = gap_for_contact_number(piece, *c.bonds.target_cn, ex).gap;
      } catch (const std::invalid_argument& e) {
        throw CaseError(c.file + ": " + e.what());
      }
    }
    m = piece_part(piece, dgap, ex);
  }
  if (cache) { // bonded anew for every case: parts are cheap to bond, whole networks are not kept
    ++cache->networks_formed;
    cache->seconds += t_packing + since(t);
  }
  double bonds = static_cast<double>(m.part.bonds);
  mpi_sum(&bonds, 1);
  m.part.bonds = static_cast<std::int64_t>(bonds);
  remove_rattlers_by_parts(c, m);
  if (m.rattlers_removed > 0) { // their bonds went with them
    double left = 0;
    for (std::size_t b = 0; b < m.bonds.size(); ++b)
      left += static_cast<std::size_t>(m.bonds.i[b]) < m.part.owned;
    mpi_sum(&left, 1);
    m.part.bonds = static_cast<std::int64_t>(left);
  }
  t_bonds += since(t);
  set_bond_law(c.bonds, m);
  m.gravity = c.loads.gravity;
  return m;
}
} // namespace bdem
