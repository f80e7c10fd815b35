#pragma once
// bonds.pairs: the bonds a user brings, as a CSV file of particle id pairs.
#include <cstddef>
#include <string>
#include <vector>

#include "model/BondPairs.hpp"

namespace bdem {

/// One pair per line "i, j" (comma separated, optional spaces): 0-based ids into the packing's
/// `particles` particles (the packing file's order); an optional header line of names ("i,j");
/// blank lines and lines starting with '#' skipped. Returns the pairs as i < j, sorted.
/// A line that is not two integer ids, an id out of range, a pair of a particle with itself and
/// a pair given twice (in either order) are CaseErrors "PATH:LINE: what" (with the earlier
/// line for a repeat); the count and first lines of the bad ones when there are several.
std::vector<BondPair> read_bond_pairs(const std::string& path, std::size_t particles);

} // namespace bdem
