#pragma once
// Rock cutting (paper Sec. 3.4, Fig. 16A): the block held by three walls, the bottom, the right
// face and the left face below the depth of cut, and a cutter coming from the left at a constant
// speed, its face inclined from the vertical (the rake angle) and a flank behind its tip, both
// segment walls (explicit runs only).
#include <vector>

#include "io/CaseFile.hpp"
#include "model/Model.hpp"

namespace bdem {

struct CuttingGeometry {
  Bounds block;
  double depth, angle, speed, length; ///< m, radians, m/s, m
  double tip_x, tip_y;                ///< the cutter's tip at time 0
  /// Time for the tip to travel `length` past the block's left face.
  double duration() const { return (block.xmin + length - tip_x) / speed; }
};

/// The geometry a case asks for on this block of disks.
CuttingGeometry cutting_geometry(const CaseConfig& c, const Particles& p);
/// The surface a cut left (the paper's "fracture surface roughness"): over the stretch the
/// cutter's tip has passed, from the block's left face to two mean diameters short of the tip
/// (clear of the crushed zone ahead of it), in bins a mean diameter wide, the top y + uy + R of
/// the disks of the intact block (fragment 0, the largest); bins without one are skipped.
struct CutSurface {
  double bin_width = 0, from_x = 0, to_x = 0;
  std::vector<double> x, height; ///< bin centres and the surface height there (m)
  double mean_depth = 0;         ///< the block's original top minus the mean height (m)
  double rms_roughness = 0;      ///< Rq: root mean square of the height about its mean (m)
  double peak_to_valley = 0;     ///< highest minus lowest bin (m)
};
/// u: a full vector of layout L.
CutSurface cut_surface(const Particles& p, const std::vector<double>& u, const DofLayout& L,
                       const std::vector<int>& fragment_of_disk, const CuttingGeometry& g,
                       double tip_x);

/// Its walls: bottom, right, left (below the cut), cutter_face, cutter_flank (the last two move);
/// kn = walls.kn (default bonds.kn), ks = contacts.ks_ratio kn, friction = contacts.friction.
std::vector<SegmentWall> cutting_walls(const CaseConfig& c, const CuttingGeometry& g);

} // namespace bdem
