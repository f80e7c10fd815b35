#pragma once
// The dynamic part of the bonded-disk law (Sec. 2.1) for the explicit solver: the paper's
// incremental bond law (Eq. 3-11). Every step the bond forces grow by D B v dt, B being the law's
// kinematics (interactions/bonded_disk) in the co-rotational frame of the bond's normal at
// mid-step, and act
// along the bond's normal at the step's end; a bond whose forces meet the strength criterion
// breaks (its pair becomes a contact, interactions/Contacts).
//
// Data layout for speed: bonds as contiguous arrays, one pass over them in parallel (static
// schedule, per-thread partials), each bond writing one 32-byte record of what it applies to its
// two disks; the particle pass gathers them through a CSR of each particle's bonds. No atomics:
// the same thread count gives bit-identical runs.
#include <cstdint>
#include <vector>

#include "interactions/Interaction.hpp"
#include "interactions/bonded_disk.hpp"
#include "interactions/pair_bonds.hpp"
#include "model/Model.hpp"

namespace bdem {

class BondedDiskDynamics final : public DynamicBonds {
public:
  /// The model's bonds, unloaded; the model must outlive it.
  explicit BondedDiskDynamics(const Model& m);

  std::string style() const override { return "bonded_disk"; }
  /// Bond forces from u(n+1) and v(n+1/2): increments along the mid-step normal (exact for a
  /// rigid rotation: the chord of each particle's arc is normal to the bisector), directions at
  /// n+1, breakage by the law's criterion at n+1. Returns the bonds' elastic energy at n.
  double update(const MotionState& s, double dt) override;
  /// (fx, fy, moment) per particle.
  void gather(std::size_t p0, std::size_t p1, double* f) const override;
  void save(SavedState& out) const override;
  void restore(const SavedState& in) override;

  void start_from(const MotionState& s, const std::vector<BondForce>& F) override;
  std::vector<BondForce> forces() const override;
  const std::vector<BondBreak>& broken() const override { return broken_; }
  std::size_t broken_count() const override { return broken_count_; }
  std::size_t newly_broken() const override { return newly_broken_; }
  double breakage_energy() const override { return breakage_energy_; }
  double mean_force() const override { return mean_force_; }
  bool joins(std::int32_t a, std::int32_t b) const override;

private:
  const Model& model_;
  BondedDiskLaw law_;
  std::size_t n_ = 0, m_ = 0;
  std::vector<std::int32_t> bi_, bj_;
  std::vector<double> li_, lj_, db_; // lever arms and sub-spring spacing d_b (Eq. 1)
  std::vector<double> fn_, fs_, mo_; // bond forces
  /// What a bond applies to i (fx, fy, mi); j gets (-fx, -fy, mj). One 32-byte record per bond,
  /// so the particle pass's gather touches one cache line per bond.
  struct Nodal {
    double fx, fy, mi, mj;
  };
  std::vector<Nodal> nodal_;
  std::vector<double> width_; // 2 min(Ri, Rj): the breakage criterion's bond width
  std::vector<BondBreak> broken_;
  BondIncidence inc_; // each particle's bonds
  std::size_t broken_count_ = 0, newly_broken_ = 0;
  double breakage_energy_ = 0, mean_force_ = 0;
};

} // namespace bdem
