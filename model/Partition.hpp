#pragma once
// A rank's share of a model for a distributed solve. The rank's Model holds the particles it owns
// first, then the ghosts (bond neighbours owned by other ranks), numbered locally; the bonds that
// touch an owned particle; the wall contacts of owned particles. Everything a rank computes about
// its owned particles is then complete, and sums over owned particles add up across the ranks.
#include <cstdint>
#include <vector>

#include "model/Particles.hpp"

namespace bdem {

/// A rank's share of a packing's disks: each with its id in the whole packing (0 .. total - 1),
/// in no particular order.
struct PackingPiece {
  Particles particles;
  std::vector<std::int64_t> id;
  std::int64_t total = 0;
};

struct Partition {
  std::vector<std::int64_t> global_id; ///< local particle -> its id in the whole model
  std::size_t owned = 0;               ///< particles [0, owned) are this rank's, the rest ghosts
  std::int64_t particles = 0;          ///< the whole model's counts
  std::int64_t bonds = 0;              ///< (lattice_part: this rank's share until summed)
  Bounds bounds{};                     ///< the whole specimen's disk bounds
  int rank = 0, ranks = 1;
  /// How many bond layers of ghosts surround the owned particles: 1 from cut_part and the parts
  /// built without the whole model (a pair bond reads its two ends), more from cut_part_layers
  /// for a law whose rows reach further (the DLSM's: 3, interactions/dlsm.hpp).
  int halo_layers = 1;

  /// A whole model (serial runs) has no partition.
  bool active() const { return particles > 0; }
};

} // namespace bdem
