#pragma once
// Assembles a Model from a case's named parts: the packing, the bonds (Eq. 12) and their law.
// Walls and loads belong to the test (cases/UcsTest) and are added by it.
#include "io/CaseFile.hpp"
#include "model/Model.hpp"

namespace bdem {

Particles build_packing(const PackingConfig& p, int rows);
/// Collective: this rank's share of the same packing (a random one relaxed by all the ranks
/// together, a packing file read by parts).
PackingPiece build_piece(const PackingConfig& p, int rows, Exchange& ex);
BondLawParams bond_law_params(const BondsConfig& b);
/// Bonds by Eq. 12 with bonds.gap, or with the gap that gives bonds.target_cn; sets m.bond_gap.
void form_bonds(const CaseConfig& c, Model& m);
/// Bonds by Eq. 12 at m.bond_gap, then rattler removal as bonds.rattlers says.
void connect(const CaseConfig& c, Model& m);
/// Drops the particles `ids` (ascending, no repeats) and re-forms the bonds of the rest at
/// m.bond_gap (rattlers included); walls and their contacts are the caller's to redo.
void remove_particles(const CaseConfig& c, Model& m, const std::vector<long>& ids);
Model build_model(const CaseConfig& c);

} // namespace bdem
