#pragma once
// The uniaxial compression test of a 3D model (Sec. 3.3.1, Fig. 14-15): frictionless platens on
// the y faces (the bottom fixed, the top moved down by U), the x and z faces free (plane stress)
// or the out-of-plane displacement uz held at zero on every particle (plane strain). Eq. 29-30
// with measuring points A, B on the x faces at mid-height and mid-depth and C, D on the central
// column at 3H/4 and H/4, and the least-squares strain of the block's interior.
#include <vector>

#include "assembly/DofMap.hpp"
#include "model/Model.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {

/// The particles' box: centres plus and minus their radii, along x, y and z.
struct Box3 {
  double lo[3], hi[3];
  double extent(int a) const { return hi[a] - lo[a]; }
  double mid(int a) const { return 0.5 * (lo[a] + hi[a]); }
};
Box3 sphere_bounds(const Particles& p);

/// The affine field u = u0 + G (x - xc) closest, in least squares, to the displacements of the
/// particles whose centres lie in the middle `fraction` of the box along each axis; G(a, b) is
/// du_a / dx_b. ModelError when those particles do not span 3D.
struct StrainFit3d {
  double G[3][3] = {};
  int particles = 0;
};
StrainFit3d fit_strain_3d(const Particles& p, const std::vector<double>& u, double fraction = 0.5);

struct Ucs3dPoints {
  int A, B, C, D;
};

struct Ucs3dMeasures {
  double force = 0;                           ///< top-platen reaction, compression positive (N)
  double strain_x = 0, strain_y = 0;          ///< A-B and C-D
  double nu = 0, E = 0, E_internal = 0;       ///< Eq. 29, Eq. 30 on the section W x D, and from C-D
  double nu_fit = 0, nu_fit_z = 0, E_fit = 0; ///< -G_xx / G_yy, -G_zz / G_yy, (F / A) / |G_yy|
  double fit_strain[3] = {};                  ///< G_xx, G_yy, G_zz
  int fit_particles = 0;
};

class Ucs3dTest {
public:
  Ucs3dTest(double displacement, double wall_kn, bool plane_strain)
      : U_(displacement), kw_(wall_kn), plane_strain_(plane_strain) {}

  /// The platens at the particles' y bounds (springs wall_kn) and their contacts.
  void apply(Model& m) const;
  /// Unknowns: ux, uy, uz of every particle, uz pinned on all in plane strain. The rigid motions
  /// the frictionless platens leave are pinned on bottom particles, which changes no strain: in
  /// plane stress ux and uz of the one nearest the bottom face's centre and uz of the one nearest
  /// the middle of its +x edge (the turn about y); in plane strain ux of the first.
  DofMap dofs(const Model& m) const;
  /// The bottom particles carrying the pins (the second: -1 in plane strain).
  std::vector<int> pinned_particles(const Model& m) const;
  /// A, B: nearest to the middles of the x faces (x = xmin, xmax at y = H/2, z = D/2); C, D:
  /// nearest to (W/2, 3H/4, D/2) and (W/2, H/4, D/2); ties to the smaller id.
  Ucs3dPoints points(const Model& m) const;
  Ucs3dMeasures measure(const Model& m, const std::vector<double>& u,
                        const std::vector<WallReaction>& reactions) const;
  bool plane_strain() const { return plane_strain_; }

private:
  double U_, kw_;
  bool plane_strain_;
};

} // namespace bdem
