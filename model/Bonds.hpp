#pragma once
// Bonds as contiguous arrays, sorted by (i, j) with i < j, each with its reference geometry.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "model/Particles.hpp"

namespace bdem {

/// 2D and 3D as Particles: nz is empty in a 2D model (find_bonds leaves it so) and holds one value
/// per bond in a 3D one (model/CubicPacking), (nx, ny, nz) then the unit normal.
struct Bonds {
  std::vector<std::int32_t> i, j; ///< particle ids, i < j
  std::vector<double> nx, ny;     ///< unit normal from i to j in the reference configuration
  std::vector<double> nz;         ///< 3D only: its z component (empty in 2D)
  std::vector<double> length;     ///< centre distance |xj - xi|
  std::vector<double> gap;        ///< length - Ri - Rj (may be slightly negative for overlaps)

  std::size_t size() const { return i.size(); }
};

/// Eq. 12 (2D: x and y only, nz left empty): a bond wherever |xj - xi| - Ri - Rj < dgap. A uniform
/// cell grid of side 2*Rmax + dgap makes this O(n) for any packing whose radii are of similar size.
Bonds find_bonds(const Particles& p, double dgap);

/// Average contact number as the paper defines it: 2 * bonds / particles (no boundary weighting).
double contact_number(std::size_t particles, std::size_t bonds);

/// The dGap of Eq. 12 that gives a requested contact number: the k-th smallest pair gap,
/// k = round(target_cn * n / 2), found by sorting the gaps of the nearby pairs, and placed midway
/// to the next distinct gap. Exact up to ties: a group of equal gaps (a lattice shell) is taken
/// whole or not at all, whichever lands closer to the target.
struct GapForContactNumber {
  double gap; ///< dGap to use
  double cn;  ///< CN it gives
};
GapForContactNumber gap_for_contact_number(const Particles& p, double target_cn);

/// How gap_for_contact_number decides, from the sorted gaps g_0 <= g_1 <= ... of the `pairs` pairs
/// closer than `searched` (shared with the distributed search, which has no sorted list): `at` is
/// g_(k-1), [lo, hi) its tie group (gaps within gap_tie of it), and the gaps around the group.
struct GapTies {
  std::size_t lo = 0, hi = 0, pairs = 0;
  double at = 0;
  double before_lo = 0, at_lo = 0;  ///< g_(lo-1) (when lo > 0), g_lo
  double last_in = 0, after_hi = 0; ///< g_(hi-1), g_hi (when hi < pairs)
};
/// Lattice shells come out of floating-point positions equal only to round-off.
inline double gap_tie(double dmean) {
  return 1e-9 * dmean;
}
/// Takes the tie group whole or leaves it, whichever lands closer to k bonds; dGap midway to the
/// next distinct gap.
GapForContactNumber choose_gap(std::size_t n, std::size_t k, const GapTies& t, double searched,
                               double dmean);

/// Number of bonds incident on each particle.
std::vector<int> bond_degree(std::size_t particles, const Bonds& b);

} // namespace bdem
