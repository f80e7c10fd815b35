#pragma once
// A bonded particle model assembled from named parts: a packing (particles), bonds with their law,
// and walls. The solvers take this and nothing else.
#include <vector>

#include "model/BondLaw.hpp"
#include "model/Bonds.hpp"
#include "model/Particles.hpp"
#include "model/Partition.hpp"
#include "model/Walls.hpp"

namespace bdem {

struct Model {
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

  BondFrame frame(std::size_t b) const {
    return BondLaw(law).frame(bonds.nx[b], bonds.ny[b], particles.radius[bonds.i[b]],
                              particles.radius[bonds.j[b]], bonds.gap[b]);
  }
};

/// Bond forces (normal, shear, moment per bond) for displacements u (ux, uy, theta per particle).
std::vector<BondForce> bond_forces(const Model& m, const std::vector<double>& u);

/// Net generalised force on every particle (3n): external wall-spring forces and weights minus the
/// bonds' internal forces, evaluated from the bond law directly (not from an assembled matrix), so
/// it is an independent check of a solve.
std::vector<double> residual_forces(const Model& m, const std::vector<double>& u);

} // namespace bdem
