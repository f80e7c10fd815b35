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

#include "interactions/Interaction.hpp"
#include "model/Walls.hpp"

namespace bdem {

/// Segment walls against 2D disks (the state's components ux, uy, theta; radius set).
class SegmentContacts final : public DynamicInteraction {
public:
  SegmentContacts(std::vector<SegmentWall> walls, double skin, std::size_t disks);

  std::string style() const override { return "segment_wall"; }
  /// Forces from positions at the state's time (the walls there too) and velocities at the half
  /// step before, the list first rebuilt if it may miss a touching pair; returns the contacts'
  /// elastic energy before the update. Counts the walls' work over dt (trapezoidal in the force)
  /// and friction's.
  double update(const MotionState& s, double dt) override;
  /// (fx, fy, moment) per disk.
  void gather(std::size_t p0, std::size_t p1, double* f) const override {
    for (std::size_t p = p0; p < p1; ++p, f += 3)
      for (long e = inc_ptr_[p]; e < inc_ptr_[p + 1]; ++e) {
        const Nodal& g = nodal_[inc_[e]];
        f[0] += g.fx;
        f[1] += g.fy;
        f[2] += g.m;
      }
  }
  void save(SavedState& out) const override;
  void restore(const SavedState& in) override;
  /// Before the first step: the list of state s (at time 0), and the walls pressing as its
  /// overlaps say, without shear: a pass of no duration, which does no work.
  void start_from(const MotionState& s);

  const std::vector<SegmentWall>& walls() const { return walls_; }
  /// Where wall w's ends are at time t.
  void ends(std::size_t w, double t, double& ax, double& ay, double& bx, double& by) const;

  /// Adds to rows (3 per disk: ux, uy, theta) a bound of the row sums |K| of the walls' contact
  /// stiffness for the stability limit (Gershgorin): any disk may come to touch every wall.
  void add_stiffness_bound(const MotionState& s, double* rows) const;
  /// Lists the candidate pairs of the state's positions, the walls at time t.
  void rebuild(const MotionState& s, double t);
  bool stale(const MotionState& s, double t) const;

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
  /// Spent in the list's checks and rebuilds (seconds, since the start).
  double detection_seconds() const { return detection_seconds_; }

private:
  double pass(const MotionState& s, double dt, double t);
  void index_pairs(std::size_t disks);
  struct Nodal {
    double fx, fy, m; // on the disk
  };
  std::vector<SegmentWall> walls_;
  double skin_;
  std::size_t disks_;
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
  double detection_seconds_ = 0;
};

} // namespace bdem
