#pragma once
// The models the tests build, in one place: triangle lattices (bare or bonded, with the tests'
// bond law), the T10 UCS specimen and its mechanisms, small clusters (one disk, a bonded pair, the
// writers' three-disk chain), a random packing between UCS walls, DOF maps (free or pinned) and
// the case texts most tests start from.
// Each builder makes exactly what its comment says; a test adds what is its own.
#include <charconv>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "assembly/DofMap.hpp"
#include "drivers/UcsTest.hpp"
#include "model/CubicPacking.hpp"
#include "model/Model.hpp"
#include "model/RandomPacking.hpp"
#include "model/TrianglePacking.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem::test {

// --- packings and bond laws ----------------------------------------------------------------------

/// The paper's triangle packing: `rows` rows of `n` and n - 1 disks of diameter 20 m.
inline TrianglePacking triangle(int n, int rows) {
  TrianglePacking t;
  t.n = n;
  t.rows = rows;
  return t;
}
inline TrianglePacking triangle(int n) {
  return triangle(n, n);
}

/// The tests' bond law: kn = 1e9, ks = r kn, sub-spring spacing dwr.
inline BondLawParams lattice_law(double r, double dwr, ShearLever lever = ShearLever::MidGap) {
  BondLawParams law;
  law.kn = 1e9;
  law.ks = r * 1e9;
  law.dwr = dwr;
  law.lever = lever;
  return law;
}

/// The disks of `t` with bonds where the gap is below gap_over_d diameters (0.01: nearest
/// neighbours; 1.01: three shells); the law is left at its defaults.
inline Model bonded_lattice(const TrianglePacking& t, double gap_over_d) {
  Model m;
  m.particles = t.build();
  m.bonds = find_bonds(m.particles, gap_over_d * t.diameter);
  return m;
}

/// A bonded triangle lattice of N rows of N disks (bonded_lattice) under lattice_law(r, dwr).
inline Model triangle_model(int N, double gap_over_d, double r, double dwr,
                            ShearLever lever = ShearLever::MidGap) {
  Model m = bonded_lattice(triangle(N), gap_over_d);
  m.law = lattice_law(r, dwr, lever);
  return m;
}

/// A bonded cubic block (model/CubicPacking: nx x ny x nz spheres of diameter 20 m, face and
/// edge-diagonal bonds) under the 3D DLSM (bonds.law = "dlsm", points with ux, uy, uz), kn = 1e9,
/// ks = r kn.
inline Model cubic_dlsm_model(int nx, int ny, int nz, double r) {
  CubicPacking c;
  c.nx = nx, c.ny = ny, c.nz = nz;
  Model m;
  m.particles = c.build();
  m.bonds = c.bonds();
  m.law = lattice_law(r, 0);
  m.law.name = "dlsm";
  m.layout = DofLayout::point3d();
  return m;
}

/// A random packing of disks with radii in [rmin, rmax] in a width x height box (RandomPacking's
/// density and solid fraction).
inline Particles random_disks(double width, double height, double rmin, double rmax,
                              std::uint64_t seed = 1) {
  RandomPacking r;
  r.width = width;
  r.height = height;
  r.rmin = rmin;
  r.rmax = rmax;
  r.seed = seed;
  return r.build();
}

// --- walls ---------------------------------------------------------------------------------------

/// A fixed wall of springs kn under the disks, at their lowest point, and the disks within
/// `tolerance` of it.
inline void add_bottom_wall(Model& m, double kn, double tolerance = 1e-6) {
  m.walls = {Wall{"bottom", 0, 1, disk_bounds(m.particles).ymin, kn, 0, 0}};
  m.wall_contacts = find_wall_contacts(m.particles, m.walls, tolerance);
}

/// The UCS's walls at the disks' bounds, springs kn: the bottom fixed, the top moved by top_uy
/// (negative: down), and the disks within `tolerance` of either.
inline void add_ucs_walls(Model& m, double kn, double top_uy, double tolerance) {
  const Bounds b = disk_bounds(m.particles);
  m.walls = {Wall{"bottom", 0, 1, b.ymin, kn, 0, 0}, Wall{"top", 0, -1, -b.ymax, kn, 0, top_uy}};
  m.wall_contacts = find_wall_contacts(m.particles, m.walls, tolerance);
}

/// The unknowns of an nx x ny x nz cubic block between UCS platens (add_ucs_walls): the model's,
/// less the rigid motions the platens leave (ux, uz of the bottom corner (0, 0, 0), uz of
/// (nx - 1, 0, 0)), which strain nothing.
inline DofMap pressed_cubic_dofs(const Model& m, int nx, int ny, int nz) {
  DofMap dofs = model_unknowns(m);
  const CubicPacking c{nx, ny, nz};
  dofs.pin(static_cast<int>(c.id(0, 0, 0)), 0);
  dofs.pin(static_cast<int>(c.id(0, 0, 0)), 2);
  dofs.pin(static_cast<int>(c.id(nx - 1, 0, 0)), 2);
  return dofs;
}

// --- the T10 UCS and its mechanisms --------------------------------------------------------------

/// The UCS test of the T`N` lattice (triangle(N)): U = 0.01 m, wall springs of 1e9 N/m.
inline UcsTest lattice_ucs(int N) {
  return UcsTest(0.01, 1e9, triangle_measure_row_y(20, N));
}
/// The UCS test of the T10 lattice.
inline UcsTest t10_ucs() {
  return lattice_ucs(10);
}

/// A disk added to a specimen (density 2700).
struct Disk {
  double x, y, radius;
};

/// The T10 lattice (nearest neighbours, lattice_law(r, dwr)) with the `extra` disks added and
/// bonded where their gaps are below 0.2 m, between the walls of t10_ucs(). Extra disks off the
/// specimen make mechanisms: (200, 100, 1) touches nothing; (210, 10 + 4 h, 10), h the row
/// height 10 sqrt(3), hangs from the last disk of row 4 on one bond.
inline Model t10_ucs_model(double r, double dwr, const std::vector<Disk>& extra = {}) {
  Model m = triangle_model(10, 0.01, r, dwr);
  if (!extra.empty()) {
    for (const Disk& d : extra)
      m.particles.add(d.x, d.y, d.radius, 2700);
    m.bonds = find_bonds(m.particles, 0.2);
  }
  t10_ucs().apply(m);
  return m;
}

// --- small clusters ------------------------------------------------------------------------------

/// 3 particles on a bent chain, bonds 0-1 and 1-2, values that would show any mix-up of columns
/// (the writer tests' model; no law).
inline Model tiny_model() {
  Model m;
  m.particles.add(0.0, 0.0, 0.5, 2600);
  m.particles.add(1.1, 0.1, 0.625, 2600);
  m.particles.add(2.25, -0.3, 0.375, 2600);
  m.bonds.i = {0, 1};
  m.bonds.j = {1, 2};
  m.bonds.nx = {0.9958932064677039, 0.9434563530497265};
  m.bonds.ny = {0.0905357460425185, -0.3314850048828503};
  m.bonds.length = {1.1045361017187261, 1.2196310917650468};
  m.bonds.gap = {-0.0204638982812739, 0.2196310917650468};
  return m;
}

/// One disk of radius 1 m at (x, y), kn = 1e9 (its contacts' stiffness), no bonds.
inline Model one_disk(double x, double y) {
  Model m;
  m.particles.add(x, y, 1, 2700);
  m.law.kn = 1e9;
  return m;
}

/// Two unit disks touching along x (gap 0), bonded unless `bonded` is false, under
/// lattice_law(ks_ratio, dwr).
inline Model disk_pair(bool bonded, double dwr = 0, double ks_ratio = 0.5) {
  Model m;
  m.particles.add(0, 0, 1, 2700);
  m.particles.add(2, 0, 1, 2700);
  if (bonded) m.bonds = find_bonds(m.particles, 0.01);
  m.law = lattice_law(ks_ratio, dwr);
  return m;
}

/// The 400 m square random packing (radii 4-6 m, seed 3) bonded at gaps below 1 m (kn = 1e9,
/// ks = 0.2 kn, dwr = 0.5) between UCS walls of 1e10 N/m, the top moved down 0.01 m.
inline Model random_ucs_model() {
  Model m;
  m.particles = random_disks(400, 400, 4, 6, 3);
  m.bonds = find_bonds(m.particles, 1.0);
  m.law = lattice_law(0.2, 0.5);
  add_ucs_walls(m, 1e10, -0.01, 1e-3);
  return m;
}

// --- DOF maps ------------------------------------------------------------------------------------

/// Every DOF of every particle an unknown: no walls hold a rigid mode, or an explicit run.
inline DofMap free_dofs(const Model& m, bool rotations = true) {
  return DofMap(m.particles.size(), rotations);
}

/// A pinned DOF: `component` (0 = ux, 1 = uy, 2 = theta) of `particle`, held at zero.
struct Pin {
  int particle, component;
};

/// free_dofs with the `pins` held at zero.
inline DofMap pinned_dofs(const Model& m, bool rotations, std::initializer_list<Pin> pins) {
  DofMap d = free_dofs(m, rotations);
  for (const Pin& p : pins)
    d.pin(p.particle, p.component);
  return d;
}

// --- case texts ----------------------------------------------------------------------------------

/// A number as a TOML float: the shortest text that reads back the same, ".0" added to a whole
/// number (60 -> "60.0").
inline std::string toml_float(double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  std::string s(buf, end);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

/// The UCS case of the T`N` lattice: diameter 20 m, kn = 1e9, dGap 0.2 m (nearest neighbours).
/// It ends in the [bonds] table, so a test may append bond keys, then tables of its own.
inline std::string lattice_case(int N) {
  return "[packing]\ntype = \"triangle\"\nN = " + std::to_string(N) +
         "\ndiameter = 20.0\n[bonds]\nkn = 1e9\ngap = 0.2\n";
}

/// A random rock specimen, width x height, radii in [2, 4] m, bonded to a contact number of 5.
/// It ends in the [bonds] table, so a test may append bond keys, then tables of its own.
inline std::string rock_case(double width, double height) {
  return "[packing]\ntype = \"random\"\nwidth = " + toml_float(width) +
         "\nheight = " + toml_float(height) +
         "\nrmin = 2.0\nrmax = 4.0\n[bonds]\ntarget_cn = 5.0\n";
}

} // namespace bdem::test
