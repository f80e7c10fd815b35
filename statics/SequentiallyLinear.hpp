#pragma once
// Quasi-static fracture of a bonded-disk network, event by event (sequentially linear analysis:
// Rots et al. 2008; the lattice models of Schlangen and van Mier 1992). The network is linear
// elastic between breaks, so under the unit load (the model's walls' prescribed displacements)
// every bond's forces, and the stresses on its sub-springs, grow in proportion to the load factor
// lambda: the lambda at which an intact bond meets the criterion of docs/breakage.md is found in
// closed form (BondedDiskLaw::critical_load_factor). The smallest over the bonds is the next
// event; its bond (and those within a relative tie tolerance of the same lambda) is removed and
// the unit load solved again. Removing a bond takes its stiffness block K_b = B^T D B = C C^T
// (C = B^T D^(1/2), rank 3 at most) out of the factor by a low-rank downdate (CHOLMOD's
// cholmod_l_updown), or, when the change's rank exceeds a limit, by factoring the damaged
// network afresh. A fragment that loses its last bond to the supported body (no pinned disk)
// and touches one wall at most carries no load (nothing else reacts a push): its wall springs
// are released and its disks get ground springs (their intact diagonal stiffness, an update of
// the factor) so the matrix stays definite, and its displacement stays zero. One that touches
// two walls would carry load as a mechanism (the platens are frictionless springs), and the run
// stops there with a reason.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "assembly/DofMap.hpp"
#include "linalg/SymmetricMatrix.hpp"
#include "model/Model.hpp"
#include "solvers/CholmodSolver.hpp"

namespace bdem {

struct SequentiallyLinearOptions {
  /// Bonds whose critical load factor lies within this fraction of the smallest break in the same
  /// event (a lattice's symmetric bonds reach their strength together, to round-off).
  double tie_tolerance = 1e-9;
  /// An event whose change of the factor has more columns than this (3 per bond, 1 per grounded
  /// unknown) refactors the damaged network from scratch instead.
  long refactor_rank = 48;
  bool refactor_always = false; ///< every event refactors (to compare against the updates)
  std::string ordering = "geometric";
};

struct BondEvent {
  double lambda = 0;              ///< the load factor at which the bonds break
  std::vector<std::size_t> bonds; ///< ascending; empty when no intact bond is loaded
  std::vector<BondBreak> kinds;   ///< how each broke
};

class SequentiallyLinear {
public:
  /// `m`: a 2D bonded-disk model with its walls set for the unit load (their prescribed
  /// displacements), no gravity; `dofs` its unknowns with the pins; `anchors` the disks holding
  /// the pins (a fragment holding none is no longer supported). Factors K and solves.
  SequentiallyLinear(const Model& m, const DofMap& dofs, std::vector<int> anchors,
                     SequentiallyLinearOptions o = {});

  /// The next event of the damaged network under the current unit solution.
  BondEvent next_event() const;
  /// Breaks the event's bonds and solves the unit load again. Returns an empty string, or why
  /// the network can no longer carry the load (a mechanism; the state is then unchanged).
  std::string apply(const BondEvent& e);

  /// The unit load's displacements (Model::layout per particle) and the walls' reactions.
  const std::vector<double>& unit_displacement() const { return u_; }
  std::vector<WallReaction> unit_reactions() const;
  /// The bonds' forces under the unit load (zero for broken ones).
  std::vector<BondForce> unit_bond_forces() const;
  const std::vector<BondBreak>& broken() const { return broken_; }
  std::size_t broken_count() const { return broken_count_; }
  /// Per particle: held by ground springs (a fragment no load reaches).
  const std::vector<std::uint8_t>& grounded() const { return grounded_; }
  /// Per wall contact of the model: released (its disk's fragment came loose).
  const std::vector<std::uint8_t>& released() const { return released_; }
  long updates() const { return updates_; }     ///< events done by a low-rank change
  long refactors() const { return refactors_; } ///< factorisations, the first one included
  double solve_seconds() const { return solve_seconds_; }
  double change_seconds() const { return change_seconds_; }

  /// The damaged network's stiffness assembled afresh: the model's intact bonds (broken ones
  /// left out) and wall contacts (released ones left out), plus each grounded particle's
  /// unknowns' ground springs (their entries of `intact_diagonal`).
  static SymmetricMatrix damaged_stiffness(const Model& m, const DofMap& dofs,
                                           const std::vector<BondBreak>& broken,
                                           const std::vector<std::uint8_t>& grounded,
                                           const std::vector<std::uint8_t>& released,
                                           const std::vector<double>& intact_diagonal);
  /// The model without its broken bonds and released wall contacts.
  static Model damaged_model(const Model& m, const std::vector<BondBreak>& broken,
                             const std::vector<std::uint8_t>& released);
  const std::vector<double>& intact_diagonal() const { return diagonal_; }
  /// The unit load in unknowns (of the wall contacts not released).
  const std::vector<double>& unit_load() const { return f_; }

private:
  void refactor();
  std::vector<double> solve(); ///< and the reduced unknowns it found
  /// The particles of the fragments that breaking `bonds` cuts off from every anchor; sets
  /// `mechanism` when such a fragment touches two walls.
  std::vector<int> detached_by(const std::vector<std::size_t>& bonds, std::string& mechanism) const;
  std::vector<WallContact> active_contacts() const;
  std::vector<double> active_load() const; ///< the unit load of the active contacts
  void add_bond_columns(std::size_t b, LowRankColumns& C) const;

  const Model& model_;
  const DofMap& dofs_;
  std::vector<int> anchors_;
  SequentiallyLinearOptions options_;
  CholmodSolver solver_;
  std::vector<double> f_, u_, diagonal_;
  std::vector<BondBreak> broken_;
  std::vector<std::uint8_t> grounded_, released_;
  std::size_t broken_count_ = 0;
  long updates_ = 0, refactors_ = 0;
  double solve_seconds_ = 0, change_seconds_ = 0;
};

} // namespace bdem
