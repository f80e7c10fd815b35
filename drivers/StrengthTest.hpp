#pragma once
// Strength tests driven past the peak (explicit runs, bonds with a strength): the unconfined
// compression of the rectangular specimen (test.type = "ucs_failure") and the Brazilian test,
// diametral compression of a disk cut from the packing (test.type = "brazilian"). Both are loaded
// by two platens, segment walls that push only, the bottom one fixed, the top one moving down at
// test.velocity; the stress is read from the platens' mean force.
#include <string>
#include <vector>

#include "io/CaseFile.hpp"
#include "model/Model.hpp"

namespace bdem {

struct StrengthGeometry {
  bool brazilian = false;
  Bounds specimen{};              ///< the disks' bounds at the start
  double breadth = 0;             ///< W (UCS) or the diameter D (Brazilian), m
  double length = 0;              ///< the platens' distance at the start: H (UCS) or D, m
  double speed = 0;               ///< the top platen's, downwards (m/s)
  double cx = 0;                  ///< the specimen's middle in x
  double platen_half_width = 0;   ///< half the platens' length: 1.5 W, or half the jaws'
  double top_y = 0, bottom_y = 0; ///< where the platens start, touching the specimen
  /// The stress the platens' force F (N per metre of thickness) stands for: UCS F / W; Brazilian
  /// the tensile stress across the loaded diameter of an elastic disk, 2 F / (pi D) (Hondros).
  double stress(double force) const;
  /// The platens' travel over H (D).
  double strain(double travel) const { return travel / length; }
};

/// The disks of `p` whose whole disk lies inside the largest circle centred in the bounds of p's
/// centres (the Brazilian specimen cut from a packing); `diameter` gets that circle's.
Particles cut_disk_specimen(const Particles& p, double& diameter);

/// test.platen_friction, or its default: 0 for the UCS, 0.5 for the Brazilian test, whose disk,
/// pressed at two points that need not lie on one vertical, would otherwise roll out.
double platen_friction(const CaseConfig& c);

StrengthGeometry strength_geometry(const CaseConfig& c, const Particles& p);
/// bottom (fixed) and top (moving down) platens, each a specimen's breadth longer than it on
/// each side, touching its lowest and highest disk; or, for a Brazilian test with
/// test.jaw_width, flat jaws that wide centred on the disk and touching its rim within their
/// reach, so the load goes in near the vertical diameter (full-width platens bear on whichever
/// disks stand highest and lowest: 22 m off the centre of a 195 m disk once, which gave
/// 0.37 MPa where other packings of the material gave 0.53-0.65 MPa). kn = walls.kn (default
/// bonds.kn), ks = contacts.ks_ratio kn, friction = platen_friction(c).
std::vector<SegmentWall> strength_platens(const CaseConfig& c, const StrengthGeometry& g);

} // namespace bdem
