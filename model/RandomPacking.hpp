#pragma once
// Dense, isotropic random packings of polydisperse disks in a W x H box, by radius growth with
// relaxation (the "grow and relax" family of methods, e.g. Lubachevsky and Stillinger 1990 in its
// soft-disk form): random centres and final radii, all radii scaled down so the disks barely
// touch, then grown in small steps back to full size; after each step overlaps are relaxed by
// moving every disk along the sum of its overlaps (a gradient step on the overlap energy) with
// the box's four sides pushing disks back in. Growth from a dilute random state keeps the contact
// network isotropic; small steps let the disks rearrange instead of jamming early.
#include <cstdint>

#include "model/Particles.hpp"

namespace bdem {

struct RandomPacking {
  double width = 2000, height = 2000;   ///< the box (m)
  double rmin = 5.2767, rmax = 10.5533; ///< radii uniform in [rmin, rmax]: mean diameter 15.83 m
  std::uint64_t seed = 1;
  double density = 2700;
  double fraction = 0.825; ///< solid fraction (the disks' area over the box's), met exactly

  Particles build() const;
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
