#pragma once
// Contacts between disks not joined by an intact bond, as in classical DEM (paper Sec. 2.1: a
// broken bond "turns into a contact pair"): a linear normal spring that only pushes, and a shear
// spring whose force grows incrementally and is capped by Coulomb friction; no cohesion. The
// kinematics are the bond law's (BondedDiskLaw::strain and internal_forces) with the contact point
// in the middle of the overlap, so a contact and a bond see the same relative motion.
//
// Pairs come from a Verlet list: every pair closer than Ri + Rj + skin when the list was built,
// found with a cell grid (O(n)); it stays complete until some disk has moved by half the skin,
// or a bond broke (its pair becomes a candidate). A pair's shear force survives rebuilds while
// the pair stays listed. The force pass runs over pairs in parallel, each writing its own record,
// and each disk gathers its pairs' records through a CSR built with the list: no atomics, and
// the same thread count gives bit-identical runs.
#include <cstdint>
#include <utility>
#include <vector>

#include "interactions/Interaction.hpp"

namespace bdem {

struct ContactParams {
  double kn = 1e9;       ///< normal stiffness (N/m per unit thickness)
  double ks = 0;         ///< shear stiffness
  double friction = 0.5; ///< Coulomb coefficient: |shear| <= friction * normal force
};

/// Contacts among 2D disks (the state's components ux, uy, theta; radius set).
class Contacts final : public DynamicInteraction {
public:
  /// Among `disks` disks; two joined by an intact bond of `bonds` are no contact (the bonds
  /// must outlive this).
  Contacts(const ContactParams& p, double skin, std::size_t disks, const DynamicBonds& bonds)
      : p_(p), skin_(skin), bonds_(bonds), disks_(disks) {}

  std::string style() const override { return "disk_contact"; }
  /// Forces from positions at n+1 and velocities at n+1/2 (shear increments over dt), the list
  /// first rebuilt if it may miss a touching pair (or bonds broke in their update of this step:
  /// update the bonds first). Returns the contacts' elastic energy before the update;
  /// friction's work adds to dissipated().
  double update(const MotionState& s, double dt) override;
  /// (fx, fy, moment) per disk.
  void gather(std::size_t p0, std::size_t p1, double* f) const override {
    for (std::size_t p = p0; p < p1; ++p, f += 3)
      for (long e = inc_ptr_[p]; e < inc_ptr_[p + 1]; ++e) {
        const Nodal& g = nodal_[inc_[e] >> 1];
        const double sign = (inc_[e] & 1) ? -1.0 : 1.0;
        f[0] += sign * g.fx;
        f[1] += sign * g.fy;
        f[2] += (inc_[e] & 1) ? g.mj : g.mi;
      }
  }
  /// The list and its history, for a checkpoint; restore() needs the same disks.
  void save(SavedState& out) const override;
  void restore(const SavedState& in) override;

  /// Adds to rows (3 per disk: ux, uy, theta) a bound of the row sums |K| of the contacts'
  /// stiffness for the stability limit (Gershgorin): the listed pairs at the state's positions,
  /// each with its springs (a lever of its radius on each disk), and any disk as touching one of
  /// its own size at least, along the diagonal (where |nx| + |ny| is largest).
  void add_stiffness_bound(const MotionState& s, double* rows) const;
  /// Lists the candidate pairs of the current positions.
  void rebuild(const MotionState& s);
  /// Whether the list may miss a touching pair now (or was never built, or must take a broken
  /// bond's pair in).
  bool stale(const MotionState& s) const;
  void invalidate() { valid_ = false; }

  std::size_t candidates() const { return pi_.size(); }
  /// The listed pairs (i < j).
  std::vector<std::pair<int, int>> all_pairs() const {
    std::vector<std::pair<int, int>> out(pi_.size());
    for (std::size_t c = 0; c < pi_.size(); ++c)
      out[c] = {pi_[c], pj_[c]};
    return out;
  }
  std::size_t touching() const { return touching_; }
  long rebuilds() const { return rebuilds_; }
  /// Spent in the list's checks and rebuilds (seconds, since the start).
  double detection_seconds() const { return detection_seconds_; }
  /// By friction, from the start to the step before the last pass's positions (as the
  /// energies the pass returns).
  double dissipated() const { return dissipated_; }
  double skin() const { return skin_; }
  /// Normal (compression positive) and shear force of each listed pair, with its disks.
  struct PairForce {
    int i, j;
    double normal, shear;
  };
  std::vector<PairForce> forces() const;

private:
  double pass(const MotionState& s, double dt);
  void index_pairs(std::size_t disks);
  struct Nodal {
    double fx, fy, mi, mj; // on i; j gets -fx, -fy and mj
  };
  ContactParams p_;
  double skin_;
  const DynamicBonds& bonds_;
  std::size_t disks_;
  bool valid_ = false;
  std::vector<std::int32_t> pi_, pj_;
  std::vector<double> fs_, fn_; // shear (history) and normal force of each pair
  std::vector<double> ref_;     // each pair's overlap in the reference packing (force-free)
  std::vector<Nodal> nodal_;
  std::vector<long> inc_ptr_;
  std::vector<std::uint32_t> inc_;
  std::vector<double> xb_, yb_; // positions at the last rebuild
  std::size_t touching_ = 0;
  long rebuilds_ = 0;
  double dissipated_ = 0, pending_ = 0;
  double detection_seconds_ = 0;
};

} // namespace bdem
