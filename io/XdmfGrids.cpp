#include "io/XdmfGrids.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "io/Hdf5File.hpp"

namespace bdem {

bool has_rotation(const DofLayout& L) {
  for (int c = 0; c < L.components; ++c)
    if (L.is_rotation(c)) return true;
  return false;
}

ParticleBox particle_box(const Particles& p) {
  ParticleBox b;
  if (p.size() == 0) return b;
  const bool three_d = p.is_3d();
  std::fill(b.lo, b.lo + 3, std::numeric_limits<double>::infinity());
  std::fill(b.hi, b.hi + 3, -std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double c[3] = {p.x[k], p.y[k], three_d ? p.z[k] : 0.0};
    for (int a = 0; a < 3; ++a) {
      const double r = a < 2 || three_d ? p.radius[k] : 0.0;
      b.lo[a] = std::min(b.lo[a], c[a] - r);
      b.hi[a] = std::max(b.hi[a], c[a] + r);
    }
  }
  return b;
}

WallShapes wall_shapes(const Model& m, const std::vector<Wall>& walls, double time,
                       const ParticleBox& box) {
  const bool three_d = wall_corners(m) == 4;
  WallShapes s;
  s.corners = wall_corners(m);
  // A planar wall is drawn across the particles' box, and a 3D wall over its z range.
  const double *lo = box.lo, *hi = box.hi;
  const auto add_line = [&](double ax, double ay, double bx, double by, double ux, double uy) {
    const double ends[2][2] = {{ax, ay}, {bx, by}};
    // 3D: the quad a(lo z), b(lo z), b(hi z), a(hi z), counter-clockwise seen from +n or -n.
    const int order[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int c = 0; c < s.corners; ++c) {
      const double* e = ends[order[c][0]];
      s.points.insert(s.points.end(), {e[0], e[1], three_d ? (order[c][1] ? hi[2] : lo[2]) : 0.0});
      s.displacement.insert(s.displacement.end(), {ux, uy, 0.0});
    }
  };
  for (const Wall& w : walls) {
    // The plane n . x = offset moved by (ux, uy); drawn along its tangent over the box's shadow.
    const double tx = -w.ny, ty = w.nx;
    double smin = std::numeric_limits<double>::infinity(), smax = -smin;
    for (double cx : {lo[0], hi[0]})
      for (double cy : {lo[1], hi[1]}) {
        smin = std::min(smin, cx * tx + cy * ty);
        smax = std::max(smax, cx * tx + cy * ty);
      }
    const double px = w.nx * w.offset + w.ux, py = w.ny * w.offset + w.uy;
    add_line(px + smin * tx, py + smin * ty, px + smax * tx, py + smax * ty, w.ux, w.uy);
  }
  for (const SegmentWall& w : m.segments) {
    const double ux = w.vx * time, uy = w.vy * time; // as SegmentContacts::ends places them
    add_line(w.ax + ux, w.ay + uy, w.bx + ux, w.by + uy, ux, uy);
  }
  return s;
}

WallShapes reference_walls(const Model& m, const ParticleBox& box) {
  WallShapes w = wall_shapes(m, m.walls, 0.0, box);
  for (std::size_t k = 0; k < w.points.size(); ++k)
    w.points[k] -= w.displacement[k];
  return w;
}

namespace xdmf {
namespace {

/// A DataItem referencing `dataset` of result.h5 by bare file name (readers resolve it against
/// the .xdmf's own folder, so a result folder can be moved or copied whole).
void hdf_item(std::ostream& x, const std::string& dims, const char* type, int precision,
              const std::string& dataset) {
  x << "<DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\""
    << precision << "\" Format=\"HDF\">result.h5:" << dataset << "</DataItem>";
}

std::string dims(std::size_t rows, int columns = 0) {
  return columns ? std::to_string(rows) + " " + std::to_string(columns) : std::to_string(rows);
}

void attribute(std::ostream& x, const std::string& indent, const std::string& name,
               const char* type, const char* center, const std::string& item_dims,
               const char* number, int precision, const std::string& dataset) {
  x << indent << "<Attribute Name=\"" << name << "\" AttributeType=\"" << type << "\" Center=\""
    << center << "\">\n"
    << indent << "  ";
  hdf_item(x, item_dims, number, precision, dataset);
  x << "\n" << indent << "</Attribute>\n";
}

void open_grid(std::ostream& x, const std::string& indent, const std::string& name,
               const GridArrays& a) {
  x << indent << "<Grid Name=\"" << name << "\" GridType=\"Uniform\">\n";
  if (!a.time.empty()) x << indent << "  <Time Value=\"" << a.time << "\"/>\n";
}

void geometry(std::ostream& x, const std::string& indent, const std::string& dataset,
              std::size_t rows, int columns) {
  x << indent << "<Geometry GeometryType=\"" << (columns == 3 ? "XYZ" : "XY") << "\">\n"
    << indent << "  ";
  hdf_item(x, dims(rows, columns), "Float", 8, dataset);
  x << "\n" << indent << "</Geometry>\n";
}

/// Inline integers 0 .. rows * columns - 1 (a handful of walls: not worth a dataset), as a
/// rows x columns array (columns 0: a list), so that a reader taking the shape from Dimensions
/// (meshio) sees one row per cell.
void inline_ints(std::ostream& x, const std::string& indent, std::size_t rows, int columns = 0) {
  x << indent << "  <DataItem Dimensions=\"" << dims(rows, columns)
    << "\" NumberType=\"Int\" Precision=\"8\" Format=\"XML\">";
  const std::size_t count = rows * static_cast<std::size_t>(columns ? columns : 1);
  for (std::size_t k = 0; k < count; ++k)
    x << (k ? " " : "") << k;
  x << "</DataItem>\n";
}

} // namespace

void write_particles_grid(std::ostream& x, const std::string& indent, const std::string& name,
                          const GridArrays& a) {
  open_grid(x, indent, name, a);
  const std::string in = indent + "  ", g = a.group + "/";
  const std::size_t n = a.particles;
  if (a.include_topology) {
    // element() counts child elements from 1: Xdmf, Domain, the particles' collection (the
    // Domain's first Grid), its first Grid, and in it Time then Topology.
    x << in << "<xi:include xpointer=\"element(/1/1/1/1/2)\"/>\n";
  } else {
    write_polyvertex_topology(x, in, n);
  }
  geometry(x, in, a.geometry, n, a.geometry_columns);
  attribute(x, in, "radius", "Scalar", "Node", dims(n), "Float", 8, "/particles/radius");
  attribute(x, in, "displacement", "Vector", "Node", dims(n, 3), "Float", 8,
            g + "displacement_xyz");
  if (a.rotation)
    attribute(x, in, "rotation", "Scalar", "Node", dims(n), "Float", 8, g + "rotation");
  if (a.velocities) {
    attribute(x, in, "velocity", "Vector", "Node", dims(n, 3), "Float", 8, g + "velocity_xyz");
    if (a.rotation)
      attribute(x, in, "angular_velocity", "Scalar", "Node", dims(n), "Float", 8,
                g + "angular_velocity");
  }
  if (a.fragments)
    attribute(x, in, "fragment", "Scalar", "Node", dims(n), "Int", 4, g + "fragment");
  // Matrix, not Vector: theta is no z displacement, so this must not become the active vector.
  attribute(x, in, a.components, "Matrix", "Node", dims(n, a.columns), "Float", 8,
            g + "displacement");
  x << indent << "</Grid>\n";
}

void write_bonds_grid(std::ostream& x, const std::string& indent, const std::string& name,
                      const GridArrays& a) {
  open_grid(x, indent, name, a);
  const std::string in = indent + "  ", g = a.group + "/";
  const std::size_t m = a.bonds;
  x << in << "<Topology TopologyType=\"Polyline\" NumberOfElements=\"" << m
    << "\" NodesPerElement=\"2\">\n"
    << in << "  ";
  hdf_item(x, dims(m, 2), "Int", 8, "/bonds/pairs");
  x << "\n" << in << "</Topology>\n";
  // The particles' own points: a bond is drawn between the centres of its two particles.
  geometry(x, in, a.geometry, a.particles, a.geometry_columns);
  attribute(x, in, "displacement", "Vector", "Node", dims(a.particles, 3), "Float", 8,
            g + "displacement_xyz");
  attribute(x, in, "normal_force", "Scalar", "Cell", dims(m), "Float", 8, g + "bond_normal_force");
  attribute(x, in, "shear_force", "Scalar", "Cell", dims(m), "Float", 8, g + "bond_shear_force");
  if (a.moment)
    attribute(x, in, "moment", "Scalar", "Cell", dims(m), "Float", 8, g + "bond_moment");
  if (a.broken) attribute(x, in, "broken", "Scalar", "Cell", dims(m), "Int", 1, g + "bond_broken");
  x << indent << "</Grid>\n";
}

void write_walls_grid(std::ostream& x, const std::string& indent, const std::string& name,
                      const GridArrays& a) {
  open_grid(x, indent, name, a);
  const std::string in = indent + "  ", g = a.group + "/";
  const std::size_t points = a.walls * static_cast<std::size_t>(a.wall_corners);
  x << in << "<Topology TopologyType=\"" << (a.wall_corners == 4 ? "Quadrilateral" : "Polyline")
    << "\" NumberOfElements=\"" << a.walls << "\" NodesPerElement=\"" << a.wall_corners << "\">\n";
  inline_ints(x, in, a.walls, a.wall_corners);
  x << in << "</Topology>\n";
  geometry(x, in, g + "wall_points", points, 3);
  attribute(x, in, "displacement", "Vector", "Node", dims(points, 3), "Float", 8,
            g + "wall_displacement");
  x << in << "<Attribute Name=\"wall\" AttributeType=\"Scalar\" Center=\"Cell\">\n";
  inline_ints(x, in, a.walls);
  x << in << "</Attribute>\n" << indent << "</Grid>\n";
}

void write_fem_grid(std::ostream& x, const std::string& indent, std::size_t nodes,
                    std::size_t elements, int nodes_per_element, const std::string& topology) {
  const std::string in = indent + "  ";
  x << indent << "<Grid Name=\"fem\" GridType=\"Uniform\">\n"
    << in << "<Topology TopologyType=\"" << topology << "\" NumberOfElements=\"" << elements
    << "\" NodesPerElement=\"" << nodes_per_element << "\">\n"
    << in << "  ";
  hdf_item(x, dims(elements, nodes_per_element), "Int", 8, "/fem/cells");
  x << "\n" << in << "</Topology>\n";
  geometry(x, in, "/fem/points", nodes, 3);
  attribute(x, in, "displacement", "Vector", "Node", dims(nodes, 3), "Float", 8,
            "/fem/displacement");
  x << indent << "</Grid>\n";
}

} // namespace xdmf
} // namespace bdem
