#pragma once
// Bond laws by name, as LAMMPS has styles: the case file's bonds.law picks one, and a new law is
// its own file plus one line in law_registry.cpp's list. A style says what the law's particles
// carry (its DofLayout), which of those DOFs its bonds make stiff, which parameters it cannot take,
// and makes the model's bonds as an interaction.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "interactions/Interaction.hpp"
#include "model/Model.hpp"

namespace bdem {

struct BondLawStyle {
  const char* name;        ///< bonds.law
  const char* description; ///< one line, for --help and messages
  DofLayout layout;        ///< the DOFs of its particles
  /// The components (bits of layout's) that carry stiffness under parameters p; the others are
  /// eliminated from the static system (the bonded disk's rotations when ks = 0 and dWR = 0).
  std::uint8_t (*stiff_components)(const BondLawParams& p);
  /// The components whose uniform value over all particles the bonds do not resist, beyond the
  /// rigid-body motions (the bonded disk's rotations when ks = 0 and dWR > 0): a test pins them
  /// on one particle.
  std::uint8_t (*floating_components)(const BondLawParams& p);
  /// Throws std::invalid_argument naming the case keys of parameters the law cannot take.
  void (*check)(const BondLawParams& p);
  /// The model's bonds (Model::bonds, law Model::law) under the law; reads the model, which must
  /// outlive it.
  std::unique_ptr<BondInteraction> (*bonds)(const Model& m);
  /// The explicit solver's part of the law: the model's bonds as they evolve with the motion
  /// (incremental, co-rotational, with their failure); reads the model, which must outlive it.
  std::unique_ptr<DynamicBonds> (*dynamics)(const Model& m);
};

/// The law registered as `name`; std::invalid_argument naming the registered ones otherwise.
const BondLawStyle& bond_law_style(const std::string& name);
/// Every registered law's name, in registration order.
std::vector<std::string> bond_law_names();

/// The keys of the bonded disk's sub-springs, lever arms and strength that `p` sets away from
/// their defaults ("bonds.dwr, bonds.cohesion"; empty when none): what a law without them
/// refuses by key, in its style's check.
std::string bonded_disk_keys_set(const BondLawParams& p);

/// The model's bonds under its own law (Model::law.name).
std::unique_ptr<BondInteraction> model_bonds(const Model& m);
/// Their dynamic part, for the explicit solver.
std::unique_ptr<DynamicBonds> model_bond_dynamics(const Model& m);

} // namespace bdem
