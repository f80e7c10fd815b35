#pragma once
// Bonds a user gives as pairs of particle ids (bonds.pairs) instead of Eq. 12's rule, and the
// same pairs renumbered when particles are dropped (rattlers, floppy particles).
#include <cstdint>
#include <vector>

#include "model/Bonds.hpp"
#include "model/Particles.hpp"

namespace bdem {

struct BondPair {
  std::int32_t i = 0, j = 0;
  bool operator==(const BondPair&) const = default;
};

/// The bonds between `pairs` (each i < j, sorted by (i, j), no repeats, ids below p.size():
/// std::invalid_argument otherwise), with their reference geometry computed as find_bonds
/// computes it, so that the pairs Eq. 12 finds give its very bonds, to the bit.
Bonds bonds_of_pairs(const Particles& p, const std::vector<BondPair>& pairs);

/// The (i, j) of bonds.
std::vector<BondPair> pairs_of(const Bonds& b);

/// The pairs among the particles left when `dropped` (ascending ids, no repeats) go, in the new
/// ids (the kept particles in their old order): a pair with a dropped end goes too.
std::vector<BondPair> pairs_without(const std::vector<BondPair>& pairs, std::size_t particles,
                                    const std::vector<long>& dropped);

} // namespace bdem
