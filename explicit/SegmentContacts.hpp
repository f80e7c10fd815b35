#pragma once
// Disks against moving segment walls (model/Walls.hpp, SegmentWall): a wall pushes a disk that
// overlaps it along the normal from its nearest point (rounded ends), compression only, with an
// incremental shear force capped by Coulomb friction on the disk's surface speed relative to the
// wall. Every pass records the force on each wall and the work its motion does.
//
// Candidates come from a Verlet list per wall (disks closer than R + skin to the segment when it
// was built), rebuilt once a disk or a wall has moved half the skin; a pair's shear force survives
// rebuilds while it stays listed.
#include <cstdint>
#include <vector>

#include "explicit/Contacts.hpp"
#include "model/Walls.hpp"

namespace bdem {

class SegmentContacts {
public:
  SegmentContacts(std::vector<SegmentWall> walls, double skin);

  const std::vector<SegmentWall>& walls() const { return walls_; }
  /// Where wall w's ends are at time t.
  void ends(std::size_t w, double t, double& ax, double& ay, double& bx, double& by) const;

  void rebuild(const DiskState& s, double t);
  bool stale(const DiskState& s, double t) const;
  /// Forces from positions at time t (walls there too) and velocities at the half step before;
  /// returns the contacts' elastic energy before the update. Counts the walls' work over dt
  /// (trapezoidal in the force) and friction's.
  double pass(const DiskState& s, double dt, double t);
  void gather(std::size_t p, double f[3]) const {
    for (long e = inc_ptr_[p]; e < inc_ptr_[p + 1]; ++e) {
      const Nodal& g = nodal_[inc_[e]];
      f[0] += g.fx;
      f[1] += g.fy;
      f[2] += g.m;
    }
  }

  struct WallForce {
    double fx = 0, fy = 0; ///< the disks' push on the wall, at the last pass
  };
  const std::vector<WallForce>& wall_forces() const { return force_; }
  /// Done by the walls' motion from the start to the last pass's positions' step before: the
  /// pass at step n+1's positions adds the work over [n, n+1], which the books, holding the
  /// energies at n, take at the next pass.
  double work() const { return work_; }
  double dissipated() const { return dissipated_; } ///< by friction, to the same step as work()
  std::size_t touching() const { return touching_; }

  void save(SavedState& out) const;
  void restore(const SavedState& in, std::size_t disks);

private:
  void index_pairs(std::size_t disks);
  struct Nodal {
    double fx, fy, m; // on the disk
  };
  std::vector<SegmentWall> walls_;
  double skin_;
  double t_built_ = 0;
  bool valid_ = false;
  std::vector<std::int32_t> wall_, disk_; // candidate pairs, sorted by (wall, disk)
  std::vector<double> fs_, fn_;
  std::vector<Nodal> nodal_;
  std::vector<long> inc_ptr_;
  std::vector<std::uint32_t> inc_;
  std::vector<double> xb_, yb_;
  std::vector<WallForce> force_, force_before_;
  double work_ = 0, work_pending_ = 0, dissipated_ = 0, slip_pending_ = 0;
  std::size_t touching_ = 0;
};

} // namespace bdem
