#pragma once
// Damped explicit dynamics of the same model the static solver takes: central-difference
// (leapfrog) time integration of every DOF of the model's layout (model/DofLayout: ux, uy, theta
// of a disk; the translations of a point), the inertia of each by its kind (a translation: the
// particle's mass; a rotation: its moment of inertia). The forces come from dynamic interactions
// (interactions/Interaction.hpp): the law's bonds (the bonded-disk law's incremental update,
// Eq. 3-11, in the co-rotational frame at mid-step), the wall springs, the contacts and the
// segment walls; the solver contains no kinematics. Cundall's local non-viscous damping brings
// quasi-static loading to rest.
//
// Data layout for speed: the particle state as structure of arrays (one per component), each
// interaction updated once per step over its whole list (parallel inside), and a particle pass
// (parallel over particles, static schedule) that gathers every interaction's forces on a block
// of particles into a small buffer and integrates them: no atomics, no virtual call per bond or
// per particle, and the same thread count gives bit-identical runs.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "assembly/DofMap.hpp"
#include "interactions/Interaction.hpp"
#include "interactions/disk_contact.hpp"
#include "interactions/segment_wall.hpp"
#include "interactions/wall_spring_dynamics.hpp"
#include "model/Model.hpp"

namespace bdem {

struct ExplicitParams {
  double damping = 0.5;     ///< Cundall local damping coefficient (paper Sec. 3.1)
  double safety = 0.8;      ///< dt = safety * the stability limit, unless dt is given
  std::optional<double> dt; ///< user time step; refused above the limit
  /// Contacts between disks without an intact bond (broken bonds' pairs among them); none when
  /// not set. The bonds break when the law has a strength (BondLawParams::breakable).
  std::optional<ContactParams> contacts;
  double skin = 0; ///< the contacts' (and segment walls') Verlet skin (m); 0: half the mean radius
  /// Bound the assembled K (Gershgorin) even where the law bounds its rows without it
  /// (DynamicBonds::add_stiffness_bound, the DLSM): for comparing the two bounds.
  bool assembled_bound = false;
};

/// A time step the model cannot take stably.
struct UnstableTimeStep : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Where the work done on the model went, up to the start n of the last step: the walls' work
/// equals the energy held (kinetic, elastic in bonds, contacts and wall springs) plus what
/// damping, friction and breakage took, up to the integration's error.
struct EnergyBalance {
  double kinetic = 0, elastic = 0;
  double initial = 0; ///< elastic energy at the start (walls placed into the disks)
  double work = 0;    ///< done on the model by the walls' motion since
  double gravity = 0; ///< done by the disks' weights since the start
  double damping = 0, friction = 0, breakage = 0;
  /// initial + work + gravity - (held + dissipated): what the books do not account for.
  double unaccounted() const {
    return initial + work + gravity - (kinetic + elastic + damping + friction + breakage);
  }
};

/// Where the steps' time went (seconds, since the start): the particle pass (gather and
/// integrate), the bond pass, the contact and segment-wall force passes, and contact detection
/// (Verlet checks and rebuilds).
struct ExplicitTimings {
  double particles = 0, bonds = 0, contacts = 0, detection = 0;
};

class ExplicitSolver {
public:
  /// DOFs that `free` does not list as unknowns are held at zero (the same pins as the static
  /// solve, so the two answer the same problem). The model's walls move as set_wall_displacement
  /// says; the model must outlive the solver.
  ExplicitSolver(const Model& model, const DofMap& free, const ExplicitParams& p);
  // The particle pass holds pointers to the interactions' members.
  ExplicitSolver(const ExplicitSolver&) = delete;
  ExplicitSolver& operator=(const ExplicitSolver&) = delete;

  /// 2 / sqrt(lambda_max(M^-1 K)), lambda_max bounded by Gershgorin's theorem on the assembled
  /// stiffness (walls included), or, for a law that bounds its bonds' rows of |K| without
  /// assembling K (the DLSM), by those rows plus the walls': a safe lower bound of the true
  /// stability limit either way.
  double critical_dt() const { return dt_crit_; }
  double dt() const { return dt_; }
  double time() const { return time_; }
  long steps() const { return steps_; }

  /// Before the first step: where the wall starts; after: where it has moved to by this step's
  /// end (the work it does on the disks counts).
  void set_wall_displacement(std::size_t wall, double ux, double uy);
  /// Before the first step: begin at displacements u (a full vector of the layout, at rest) with
  /// bond forces F (one per bond, as the static solve's bond_forces gives them), e.g. a static
  /// equilibrium, instead of the unloaded reference. Segment walls press on the disks as their
  /// overlaps at u say.
  void start_from(const std::vector<double>& u, const std::vector<BondForce>& F);
  const std::vector<Wall>& walls() const { return walls_.walls(); }
  /// What each particle carries: the model's layout.
  const DofLayout& layout() const { return layout_; }

  /// Advance one step: u(n) -> u(n+1), v(n-1/2) -> v(n+1/2), the interactions' forces to n+1.
  void step();
  /// Advance one step along a prescribed motion instead of the equations of motion: the state
  /// becomes u(n+1) and v(n+1/2) (full vectors), and the bonds, contacts and segment walls
  /// respond as in step().
  void advance_kinematically(const std::vector<double>& u_next, const std::vector<double>& v_half);

  std::vector<double> displacement() const; ///< full vector at the current step
  std::vector<double> velocity() const;     ///< full vector, at the last half step
  std::vector<BondForce> bond_forces() const;
  std::vector<WallReaction> wall_reactions() const;

  /// 1/2 sum m v(n-1/2) v(n+1/2) at the start n of the last step.
  double kinetic_energy() const { return kinetic_; }
  /// Kinetic plus elastic (bonds and walls) energy at the start n of the last step: the quantity
  /// the leapfrog conserves (exactly for a linear model, undamped).
  double total_energy() const { return kinetic_ + potential_; }
  /// The elastic part of that (bonds and walls), summed during the step at no extra pass.
  double elastic_energy() const { return potential_; }
  /// max |net force| on a free translation / mean |bond force|, at the last step.
  double unbalanced_ratio() const { return unbalanced_; }

  /// Per bond: BondBreak::none while intact, else how it broke.
  const std::vector<BondBreak>& broken() const { return bonds_->broken(); }
  std::size_t broken_count() const { return bonds_->broken_count(); }
  /// Elastic energy the bonds held when they broke (lost with them), since the start.
  double breakage_energy() const { return bonds_->breakage_energy(); }
  EnergyBalance energy() const;
  const ExplicitTimings& timings() const { return timings_; }

  /// The whole state after the last step (disks, walls, bonds with their broken flags and
  /// forces, contacts with their shear history, the energy books), for a checkpoint; restore()
  /// on a solver of the same model and parameters continues bit for bit.
  void save(SavedState& out) const;
  void restore(const SavedState& in);
  /// The contacts, when the run has them.
  const Contacts* contacts() const { return contacts_ ? &*contacts_ : nullptr; }
  /// The model's segment walls (their forces and work), when it has any.
  const SegmentContacts* segment_walls() const { return segments_ ? &*segments_ : nullptr; }

private:
  /// The particles' state now, at `time`.
  MotionState motion_state(double time) const;
  /// The integration of the forces on particles [p0, p1) of one thread's share.
  struct PassSums {
    double kinetic = 0, fmax = 0, damped = 0, weight_height = 0;
  };
  template <int NC>
  void integrate(std::size_t p0, std::size_t p1, double* force, PassSums& sums);
  template <class I>
  double timed_update(I& interaction);
  /// Contacts and segment walls from the state at the step's end: their energies at its start.
  std::pair<double, double> contact_updates();
  /// The stability limit of the unknowns `free` (Gershgorin, with the contacts' and segment
  /// walls' bounds), then the time step the parameters ask for.
  void choose_time_step(const DofMap& free);
  /// The bound of lambda_max(M^-1 K) over the unknowns `free`, with `extra` (the layout's
  /// components per particle) added to the rows of |K|.
  double stiffness_bound(const DofMap& free, std::vector<double> extra) const;

  const Model& model_;
  ExplicitParams params_;
  DofLayout layout_;
  std::size_t n_ = 0;
  int nc_ = 0; // components per particle
  // particles: reference coordinates by axis; displacements and velocities by component
  std::array<std::vector<double>, 3> x0_;
  std::array<std::vector<double>, 6> u_, v_;
  std::vector<double> inv_mass_, inv_inertia_, radius_;
  std::array<const double*, 6> inv_of_{}; // of component c: inv_mass_ or inv_inertia_
  std::vector<std::uint8_t> free_;        // bit c: component c integrates
  std::uint8_t translations_ = 0;         // bit c: component c is a translation
  int cy_ = 1;                            // the y translation (gravity acts along -y)
  // the interactions, and those the particle pass gathers, in order
  std::unique_ptr<DynamicBonds> bonds_;
  WallSpringDynamics walls_;
  std::optional<Contacts> contacts_;
  std::optional<SegmentContacts> segments_;
  std::vector<const DynamicInteraction*> gathered_;
  double damping_work_ = 0, initial_elastic_ = 0;
  double gravity_work_ = 0, mass_uy_start_ = 0; // the weights' work, and sum m uy at step 0
  ExplicitTimings timings_;
  double dt_crit_ = 0, dt_ = 0, time_ = 0;
  long steps_ = 0;
  double kinetic_ = 0, potential_ = 0, unbalanced_ = 0;
};

} // namespace bdem
