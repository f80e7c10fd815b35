#pragma once
// The grids of result.xdmf (docs/output.md): the particles, the bonds between them, the walls and,
// for `bdem compare`, the FEM's mesh, each a Grid of its own in the Domain (ParaView shows them as
// the blocks of one multiblock data set), all of them direct references into result.h5. Shared by
// the static writers (one Uniform grid each) and the frame writer (one Temporal collection each,
// a Uniform grid per frame).
#include <hdf5.h>

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include "model/Model.hpp"

namespace bdem {

/// Walls drawn as cells: in 2D each wall one 2-node line, in 3D one 4-node quad (the wall's plane
/// across the specimen's z range). Planar walls (Model::walls) span the particles' bounding box
/// (radii included) along the wall; segment walls (Model::segments) are their segment. Points
/// hold x, y, z (z = 0 in 2D), `corners` per wall, planar walls first, then the segments.
struct WallShapes {
  int corners = 2;
  std::vector<double> points;       ///< 3 per point, corners points per wall
  std::vector<double> displacement; ///< 3 per point: how far each moved from its place at time 0
  std::size_t walls() const { return points.size() / (3 * static_cast<std::size_t>(corners)); }
};

/// The particles' reference bounding box, radii included (z 0 in 2D; all 0 without particles).
struct ParticleBox {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
};
ParticleBox particle_box(const Particles& p);

/// The model's walls with planar wall w displaced by (ux, uy) of walls[w] (the model's own, or an
/// explicit solver's as it moves them) and each segment wall where it is at `time`; planar walls
/// drawn across `box`.
WallShapes wall_shapes(const Model& m, const std::vector<Wall>& walls, double time,
                       const ParticleBox& box);
/// The walls of a static result at their reference places, each with the displacement its load
/// prescribes (the particles' geometry is their reference too: Warp By Vector moves both alike).
WallShapes reference_walls(const Model& m, const ParticleBox& box);
/// Whether particles of layout L carry a rotation (disks: theta), so the grids have rotation,
/// angular_velocity and the bonds' moment.
bool has_rotation(const DofLayout& L);
/// How many walls wall_shapes draws, and with how many corners each.
inline std::size_t wall_count(const Model& m) {
  return m.walls.size() + m.segments.size();
}
inline int wall_corners(const Model& m) {
  return m.particles.is_3d() ? 4 : 2;
}

namespace hdf5 {

/// The arrays of one time that ParaView draws, as datasets PREFIX<name> under `parent` (PREFIX
/// e.g. "/solution/" under the file, "" under a frame's group), each a plain dataset because
/// ParaView's XDMF 3 reader evaluates no HyperSlab: displacement_xyz n x 3 (ux, uy, 0), rotation
/// n (a layout with one rotation: theta), and with `velocity` velocity_xyz n x 3 (vx, vy, 0) and
/// angular_velocity n (omega). u and velocity are full vectors of layout L for n particles.
void write_particle_arrays(hid_t parent, const std::string& prefix, const DofLayout& L,
                           std::size_t n, const std::vector<double>& u,
                           const std::vector<double>* velocity);
/// bond_normal_force m, bond_shear_force m and, with `moment`, bond_moment m.
void write_bond_arrays(hid_t parent, const std::string& prefix,
                       const std::vector<BondForce>& forces, bool moment);
/// wall_points and wall_displacement, both (walls x corners) x 3.
void write_wall_arrays(hid_t parent, const std::string& prefix, const WallShapes& walls);

} // namespace hdf5

namespace xdmf {

/// What result.h5 holds for one grid's time (a static solution or one frame): the group whose
/// datasets the attributes reference (e.g. "/solution", "/frames/3") and which of them exist.
struct GridArrays {
  std::string group;
  std::size_t particles = 0, bonds = 0, walls = 0;
  int wall_corners = 2;
  int dim = 2;                   ///< of the particles' coordinates
  std::string geometry;          ///< the particles' position dataset
  int geometry_columns = 2;      ///< its columns: 2 (XY) or 3 (XYZ)
  std::string components;        ///< the full vector's column names, e.g. "ux_uy_theta"
  int columns = 3;               ///< and their count
  bool rotation = false;         ///< rotation (and, with velocities, angular_velocity) datasets
  bool velocities = false;       ///< velocity_xyz (and the n x c velocity) datasets
  bool fragments = false;        ///< fragment (int32)
  bool moment = false;           ///< bond_moment
  bool broken = false;           ///< bond_broken (int8)
  std::string time;              ///< the Time element's value; empty: none (a static result)
  bool include_topology = false; ///< the particles' Topology by XInclude of the first frame's
};

/// One Uniform grid each, at `indent`, every child two spaces deeper.
void write_particles_grid(std::ostream& x, const std::string& indent, const std::string& name,
                          const GridArrays& a);
void write_bonds_grid(std::ostream& x, const std::string& indent, const std::string& name,
                      const GridArrays& a);
void write_walls_grid(std::ostream& x, const std::string& indent, const std::string& name,
                      const GridArrays& a);
/// The FEM's mesh: `nodes` points from /fem/points (x, y, z), `elements` cells of the XDMF
/// topology `topology` (Quadrilateral, Quadrilateral_8, Quadrilateral_9) from /fem/cells, node
/// attribute displacement from /fem/displacement.
void write_fem_grid(std::ostream& x, const std::string& indent, std::size_t nodes,
                    std::size_t elements, int nodes_per_element, const std::string& topology);

} // namespace xdmf
} // namespace bdem
