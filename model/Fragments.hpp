#pragma once
// What breakage left: the fragments (connected components of the intact bonds) and the fracture
// length (the broken bonds' cross-sections, w = 2 min(Ri, Rj) each, as the breakage criterion
// measures a bond; docs/breakage.md).
#include <cstddef>
#include <vector>

#include "model/BondLaw.hpp"
#include "model/Bonds.hpp"
#include "model/DofLayout.hpp"
#include "model/Particles.hpp"

namespace bdem {

struct Fragment {
  std::size_t disks = 0;
  double area = 0;         ///< sum of pi R^2
  double cx = 0, cy = 0;   ///< centroid of that area
  double aspect_ratio = 1; ///< sqrt(lambda_max / lambda_min) of the area's second moments
};

struct FragmentStats {
  std::vector<Fragment> fragments; ///< largest (by area) first
  std::vector<int> of_disk;        ///< each disk's fragment (index into fragments)
  double fracture_length = 0;      ///< sum over broken bonds of 2 min(Ri, Rj)
  std::size_t broken = 0;
};

/// Disks at their reference positions.
FragmentStats find_fragments(const Particles& p, const Bonds& b,
                             const std::vector<BondBreak>& broken);
/// Disks at x + ux, y + uy: u is a full vector of layout L (L.components values per disk).
FragmentStats find_fragments(const Particles& p, const Bonds& b,
                             const std::vector<BondBreak>& broken, const std::vector<double>& u,
                             const DofLayout& L);

} // namespace bdem
