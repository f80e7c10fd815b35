#pragma once
// Assembles a Model from a case's named parts: the packing, the bonds (Eq. 12) and their law.
// Walls and loads belong to the test (drivers/UcsTest) and are added by it.
#include "io/CaseFile.hpp"
#include "model/Model.hpp"
#include "parallel/Exchange.hpp"

namespace bdem {

Particles build_packing(const PackingConfig& p, int rows);
/// Collective: this rank's share of the same packing (a random one relaxed by all the ranks
/// together, a packing file read by parts).
PackingPiece build_piece(const PackingConfig& p, int rows, Exchange& ex);
/// The law's parameters from the case's bonds (CaseError for keys the law cannot take).
BondLawParams bond_law_params(const BondsConfig& b);
/// Sets m.law from the case's bonds and m.layout from the law's style.
void set_bond_law(const BondsConfig& b, Model& m);
/// 2 or 3: the packing's dimension, which the law's must be (CaseError naming bonds.law and
/// packing.type where they differ).
int case_dimension(const CaseConfig& c);
/// A 3D case (packing.type = "cubic") refused by what does not run on one yet: CaseError
/// `FILE: packing.type = "cubic" is a 3D model, and WHAT does not run on one yet (...)`.
void refuse_3d(const CaseConfig& c, const std::string& what);
/// Bonds by Eq. 12 with bonds.gap, or with the gap that gives bonds.target_cn; sets m.bond_gap.
/// A packing with bonds of its own (the cubic lattice) takes those (m.bond_gap 0).
void form_bonds(const CaseConfig& c, Model& m);
/// Bonds by Eq. 12 at m.bond_gap, then rattler removal as bonds.rattlers says.
void connect(const CaseConfig& c, Model& m);
/// Drops the particles `ids` (ascending, no repeats) and re-forms the bonds of the rest at
/// m.bond_gap (rattlers included); walls and their contacts are the caller's to redo.
void remove_particles(const CaseConfig& c, Model& m, const std::vector<long>& ids);
Model build_model(const CaseConfig& c);

/// What a case's model needs in memory, roughly (the bytes of its particles, bonds and, for the
/// static tests on CHOLMOD, the factor).
struct MemoryEstimate {
  double particles = 0, bonds = 0, factor_entries = 0, bytes = 0;
};
MemoryEstimate estimate_memory(const CaseConfig& c, double particles, double bond_gap);
/// The memory this process can have: /proc/meminfo's MemAvailable (else the physical pages),
/// within the cgroup's limit.
double machine_memory_bytes();

/// contacts.skin at most this many mean disk diameters.
constexpr double kMaxSkinDiameters = 5;
/// The explicit keys checked against the model's size (contacts.skin); CaseError names the key.
void check_explicit_scales(const CaseConfig& c, const Model& m);

} // namespace bdem
