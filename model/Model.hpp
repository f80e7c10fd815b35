#pragma once
// A bonded particle model assembled from named parts: a packing (particles), bonds with their law,
// and walls.
#include <vector>

#include "model/BondLaw.hpp"
#include "model/Bonds.hpp"
#include "model/DofLayout.hpp"
#include "model/Particles.hpp"
#include "model/Partition.hpp"
#include "model/Walls.hpp"

namespace bdem {

struct Model {
  /// What each particle carries (its dimension and DOFs): the bond law's (its style's layout,
  /// set when the model is built), 2D disks unless the law says otherwise. Full vectors of the
  /// model (displacements, forces) hold layout.components values per particle.
  DofLayout layout = DofLayout::disk2d();
  Particles particles;
  Bonds bonds;
  double bond_gap = 0;              ///< the dGap of Eq. 12 the bonds were formed with
  std::size_t rattlers_removed = 0; ///< particles dropped for having fewer than 2 bonds
  std::size_t floppy_removed = 0;   ///< particles dropped for moving in a mechanism
  BondLawParams law;
  std::vector<Wall> walls;
  std::vector<WallContact> wall_contacts;
  std::vector<SegmentWall> segments; ///< explicit runs only: moving walls disks touch and leave
  double gravity =
      0; ///< m/s^2 along -y: each disk's weight, a load of the static and explicit runs
  /// Set on a rank's part of a distributed model (cut_part); inactive on a whole model.
  Partition part;

  /// Particles this process answers for: all of a whole model, the owned ones of a part.
  std::size_t owned() const { return part.active() ? part.owned : particles.size(); }
};

} // namespace bdem
