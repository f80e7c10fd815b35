#pragma once
// Rigid frictionless planar walls. A disk that touches a wall gets a normal spring to it (the
// interaction interactions/wall_spring.hpp); a prescribed wall displacement then enters the
// static problem as a load.
#include <string>
#include <vector>

#include "model/Particles.hpp"

namespace bdem {

struct Wall {
  std::string name;
  double nx = 0, ny = 1; ///< unit normal pointing into the specimen
  double offset = 0;     ///< the wall plane is n . x = offset
  double kn = 0;         ///< normal spring stiffness of each disk-wall contact
  double ux = 0, uy = 0; ///< prescribed displacement
};

/// A wall of explicit runs: the segment a-b (any orientation) moving at a constant velocity,
/// pushing disks that touch it (compression only) with friction. A cutter is one, inclined.
struct SegmentWall {
  std::string name;
  double ax = 0, ay = 0, bx = 1, by = 0; ///< ends at time 0 (m)
  double vx = 0, vy = 0;                 ///< velocity (m/s)
  double kn = 1e9;                       ///< normal stiffness of a disk-wall contact (N/m)
  double ks = 0;                         ///< its shear stiffness
  double friction = 0;                   ///< Coulomb coefficient
};

/// The point of segment a-b nearest to (x, y).
inline void nearest_on_segment(double ax, double ay, double bx, double by, double x, double y,
                               double& qx, double& qy) {
  const double ex = bx - ax, ey = by - ay, l2 = ex * ex + ey * ey;
  double s = l2 > 0 ? ((x - ax) * ex + (y - ay) * ey) / l2 : 0.0;
  s = s < 0 ? 0.0 : s > 1 ? 1.0 : s;
  qx = ax + s * ex;
  qy = ay + s * ey;
}

struct WallContact {
  int wall;
  int particle;
};

/// The index of the wall called `name`, or -1.
int wall_index(const std::vector<Wall>& walls, const std::string& name);

/// Disks whose surface lies within `tolerance` of (or beyond) a wall plane.
std::vector<WallContact> find_wall_contacts(const Particles& p, const std::vector<Wall>& walls,
                                            double tolerance);

/// Force the specimen exerts on each wall (x, y), and its normal part, compression positive
/// (interactions/wall_spring.hpp computes it).
struct WallReaction {
  double fx = 0, fy = 0, normal = 0;
};

} // namespace bdem
