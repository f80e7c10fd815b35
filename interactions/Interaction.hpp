#pragma once
// Interactions: every force law between particles (the bonds of a law, the wall springs, the
// contacts, the segment walls) behind one interface, so that the solvers contain no kinematics
// and a new law is an addition, not a fork.
//
// An Interaction is one law over a list of particle tuples (MFEM's integrators: one object gives
// the action, the gradient and the energy of its term). A tuple is a list of particles, not a
// fixed pair: a bond has two, a wall spring one, and a law whose force depends on a particle's
// whole bonded cloud (the 3D DLSM's shear spring) has more. The implicit assembly asks each
// interaction for its tangent blocks; residual checks and energies ask for the action and the
// energy. Vectors are full vectors of the model's DofLayout (model/DofLayout.hpp): `components`
// values per particle, particle after particle.
//
// The explicit solver asks a DynamicInteraction instead: forces that evolve with the motion
// (incremental, co-rotational, with history and failure), updated once per step over the whole
// list and gathered by particle ranges, so the hot loops stay loops over contiguous arrays and no
// virtual call is made per bond.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "model/BondLaw.hpp"
#include "model/DofLayout.hpp"
#include "model/SavedState.hpp"

namespace bdem {

class Interaction {
public:
  virtual ~Interaction() = default;
  /// The registered name of the law ("bonded_disk", "central", "wall_spring").
  virtual std::string style() const = 0;
  /// The layout of the particles it acts on.
  virtual const DofLayout& layout() const = 0;
  /// Number of tuples.
  virtual std::size_t size() const = 0;
  /// The most particles a tuple has.
  virtual int max_arity() const = 0;
  /// Writes the particles of tuple k into ids (room for max_arity()); returns how many.
  virtual int particles(std::size_t k, std::int32_t* ids) const = 0;
  /// The gradient of the action of tuple k about the reference state: a square block of
  /// (arity * components) rows, column-major, the particles in the order particles() gives and
  /// each particle's components in layout order.
  virtual void tangent(std::size_t k, double* K) const = 0;
  /// Whether every tangent() block is symmetric. The symmetric assemblies (StiffnessAssembler,
  /// which keeps the lower triangle, and BlockRowAssembler's CHOLMOD/PETSc consumers) refuse an
  /// interaction that is not; assembly/assemble_general takes any.
  virtual bool symmetric() const { return true; }
  /// The action: adds the internal forces of tuple k at displacements u (a full vector) into r (a
  /// full vector). The force acting on the particles is its negative.
  virtual void add_internal_force(std::size_t k, const double* u, double* r) const = 0;
  /// The elastic energy tuple k holds at displacements u.
  virtual double energy(std::size_t k, const double* u) const = 0;
};

/// The bonds of a law (interactions/law_registry.hpp makes them): an interaction whose tuple k is
/// bond k of the model (Model::bonds), which also gives the forces a bond carries, for the
/// outputs and for an explicit run started from a static state.
class BondInteraction : public Interaction {
public:
  /// Bond k's forces at displacements u (a full vector): normal (tension positive), shear and
  /// moment; the parts a law does not have are 0.
  virtual BondForce force(std::size_t k, const double* u) const = 0;
};

/// The explicit solver's particle state as structure of arrays: what a dynamic interaction reads.
struct MotionState {
  std::size_t n = 0;
  int components = 0;
  const double* x0[3] = {nullptr, nullptr, nullptr}; ///< reference coordinates, by axis
  const double* u[6] = {}; ///< displacements by component, at `time` (n+1 in a step's update)
  const double* v[6] = {}; ///< velocities by component, at the half step before (n+1/2)
  const double* radius = nullptr;
  long step = 0;   ///< n: the steps taken before the one being taken (0: the first)
  double time = 0; ///< of u
};

class DynamicInteraction {
public:
  virtual ~DynamicInteraction() = default;
  virtual std::string style() const = 0;
  /// Forces at n+1 from u(n+1) and v(n+1/2) over the step dt (the wall springs': at n, from
  /// the state at the step's start; interactions/wall_spring_dynamics.hpp). Returns the elastic
  /// energy the interaction held at the step's start n (the energy books' share).
  virtual double update(const MotionState& s, double dt) = 0;
  /// Adds the forces acting on particles [p0, p1) into f: (p1 - p0) * components values,
  /// particle-major. Called from every thread on disjoint ranges.
  virtual void gather(std::size_t p0, std::size_t p1, double* f) const = 0;
  /// Its whole state (forces, history, flags), for a checkpoint; restore() on an interaction of
  /// the same model continues bit for bit.
  virtual void save(SavedState& out) const = 0;
  virtual void restore(const SavedState& in) = 0;
};

/// A bond law's dynamic part: the bonds' forces, and their failure.
class DynamicBonds : public DynamicInteraction {
public:
  /// Before the first step: begin at state s (at rest) with bond forces F (one per bond, as the
  /// static solve's bond forces give them) instead of zero, acting along the bonds' frames at s.
  virtual void start_from(const MotionState& s, const std::vector<BondForce>& F) = 0;
  /// Per bond: normal (tension positive), shear and moment (the parts a law does not have are 0).
  virtual std::vector<BondForce> forces() const = 0;
  /// Per bond: BondBreak::none while intact, else how it broke.
  virtual const std::vector<BondBreak>& broken() const = 0;
  virtual std::size_t broken_count() const = 0;
  /// Bonds that broke in the last update.
  virtual std::size_t newly_broken() const = 0;
  /// Elastic energy the bonds held when they broke, since the start.
  virtual double breakage_energy() const = 0;
  /// Mean |force| of the intact bonds at the last update (the unbalanced ratio's scale).
  virtual double mean_force() const = 0;
  /// Whether an intact bond joins particles a and b (then their pair is no contact).
  virtual bool joins(std::int32_t a, std::int32_t b) const = 0;
  /// For the stability limit without an assembled stiffness: adds to rows (the layout's
  /// components per particle) a bound of each free row's sum of |K| over the free columns of
  /// the bonds' stiffness K, `free` giving per particle bit c for a free component c. False: the
  /// law gives none, and the solver bounds the assembled K (Gershgorin).
  virtual bool add_stiffness_bound(const std::uint8_t* /*free*/, double* /*rows*/) const {
    return false;
  }
};

} // namespace bdem
