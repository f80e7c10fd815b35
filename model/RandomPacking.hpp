#pragma once
// Dense, isotropic random packings of polydisperse disks in a W x H box, by radius growth with
// relaxation (the "grow and relax" family of methods, e.g. Lubachevsky and Stillinger 1990 in its
// soft-disk form). Final radii are drawn first; centres are random but stratified by area (rows
// cut into one slot per disk, as wide as its area asks), so that the density is even from the
// start instead of holding clusters that would jam early. All radii are scaled down to a solid
// fraction of 0.3 and grown back to full size in 10 equal steps of radius. After each step,
// overlaps are relaxed by Gauss-Seidel sweeps that push each overlapping pair apart along its
// normal, over-relaxed (SOR, omega 1.92 with the excess capped, 1.3 once the deepest overlap is
// below 5% of the mean radius, which keeps the contact fabric isotropic) because plain projection
// needs thousands of sweeps near jamming; the box's four sides are hard, and a disk held by one
// passes its share of a separation to the other disk. Sweeps stop once the deepest overlap is below
// 1% of the mean radius (2% while growing; at most 10 sweeps per growth step, 2000 at full size).
// A packing too dense to unjam has its over-relaxation wound down after 400 sweeps, so it settles
// as plain Gauss-Seidel would.
//
// Speed: the pairs come from a Verlet list (pairs within reach + a skin of one mean radius),
// rebuilt only when some disk may have moved or grown by half the skin, and the sweeps run by
// strips in parallel, on threads and across ranks (PackingRelaxer.hpp); the packing is bit for
// bit the same on any number of either.
#include <cstdint>

#include "parallel/Exchange.hpp"
#include "model/Particles.hpp"
#include "model/Partition.hpp"

namespace bdem {

struct RandomPacking {
  double width = 2000, height = 2000;   ///< the box (m)
  double rmin = 5.2767, rmax = 10.5533; ///< radii uniform in [rmin, rmax]: mean diameter 15.83 m
  std::uint64_t seed = 1;
  double density = 2700;
  double fraction = 0.825; ///< solid fraction (the disks' area over the box's), met exactly

  Particles build() const;
  /// Collective: the same packing built by the ranks of `ex` together, each ending with the disks
  /// of its strips (no rank holds them all).
  PackingPiece build_piece(Exchange& ex) const;
};

/// How good a packing is. Overlaps are relative to the mean radius.
struct PackingQuality {
  double fraction = 0;     ///< sum of disk areas over the box area
  double mean_overlap = 0; ///< over contacting pairs
  double max_overlap = 0;
  double fabric_anisotropy = 0; ///< deviatoric norm of the contact-normal fabric, away from walls
  std::size_t contacts = 0;
};

/// Contacts are pairs closer than the sum of their radii (plus `touch`, relative to the mean
/// radius); the fabric counts only contacts of disks farther than `margin` mean diameters from
/// the box's sides.
PackingQuality packing_quality(const Particles& p, double width, double height, double touch = 1e-3,
                               double margin = 5);

} // namespace bdem
