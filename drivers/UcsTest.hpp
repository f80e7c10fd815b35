#pragma once
// The uniaxial compression test of Sec. 3.1.1 (Fig. 3): bottom wall fixed, top wall moved down by
// U; Poisson's ratio from the measuring points A, B (lateral) and C, D (axial) by Eq. 29, Young's
// modulus by Eq. 30 and from the C-D strain, and their plane-strain readings by Eq. 31-32.
#include "assembly/DofMap.hpp"
#include "model/Model.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {

struct UcsPoints {
  int A, B, C, D;
};

struct UcsMeasures {
  double nu = 0, E = 0, E_internal = 0;
  double nu_plane_strain = 0, E_plane_strain = 0;
  double force = 0;                  ///< top-wall reaction, compression positive
  double strain_x = 0, strain_y = 0; ///< from A-B and C-D
  /// Least-squares affine fit of the displacements of the disks in the central part of the
  /// specimen (the middle half in x and in y): robust where Eq. 29's four points are not.
  double nu_fit = 0, E_fit = 0;
  double fit_strain_x = 0, fit_strain_y = 0;
  int fit_particles = 0;
};

/// The affine field u = u0 + G (x - xc) closest, in least squares, to the displacements of the
/// particles whose centres lie in the middle `fraction` of the specimen's bounds in x and in y.
struct StrainFit {
  double exx = 0, eyy = 0, exy = 0, eyx = 0; ///< dux/dx, duy/dy, dux/dy, duy/dx
  int particles = 0;
};
/// u holds `components` values per particle, ux and uy first.
StrainFit fit_strain(const Particles& p, const std::vector<double>& u, double fraction = 0.5,
                     int components = 3);
/// The same over a model's owned particles within the middle `fraction` of `bounds`; on a
/// rank's part the sums are added up over the ranks (collective).
StrainFit fit_strain(const Model& m, const Bounds& bounds, const std::vector<double>& u,
                     double fraction = 0.5);

/// What the measures need of the whole specimen, taken before it is cut into ranks' parts:
/// the measuring points (ids in the whole model) with their positions, and the bounds.
struct UcsFrame {
  UcsPoints points;
  double xA = 0, xB = 0, yC = 0, yD = 0;
  Bounds bounds{};
};

class UcsTest {
public:
  /// measure_row_y: height of the row holding A and B (triangle: row floor(rows/2)); NaN for
  /// packings without rows, where A and B are the disks nearest the midpoints of the left and
  /// right sides.
  UcsTest(double displacement, double wall_kn, double measure_row_y)
      : U_(displacement), kw_(wall_kn), row_y_(measure_row_y) {}

  /// Adds the bottom (fixed) and top (moving) walls at the specimen's bounds and their contacts.
  void apply(Model& m) const;
  /// Unknowns: the components the law makes stiff (model_unknowns); pins remove the rigid modes
  /// the frictionless walls leave (x-translation, and what the law leaves floating: the uniform
  /// rotation when ks = 0, dWR > 0).
  DofMap dofs(const Model& m) const;
  /// The bottom-row particle nearest x = W/2 (ties to the smaller x) carries the pins. Ids are
  /// the whole model's; on a rank's part these (and points, frame) are chosen over all ranks,
  /// as one process would choose them (collective).
  int pinned_particle(const Model& m) const;
  UcsPoints points(const Model& m) const;
  /// The points (whole ids) and bounds the measures need; on a part, collective.
  UcsFrame frame(const Model& m) const;
  UcsMeasures measure(const Model& m, const std::vector<double>& u,
                      const std::vector<WallReaction>& reactions) const {
    return measure_at(m, u, reactions, U_);
  }
  /// `m` is the whole model `f` was taken from, or a rank's part of it (then collective).
  UcsMeasures measure(const UcsFrame& f, const Model& m, const std::vector<double>& u,
                      const std::vector<WallReaction>& reactions) const {
    return measure_at(f, m, u, reactions, U_);
  }
  /// The same while the top wall has moved down by U (explicit loading, Eq. 29-30 at time t).
  UcsMeasures measure_at(const Model& m, const std::vector<double>& u,
                         const std::vector<WallReaction>& reactions, double U) const {
    return measure_at(frame(m), m, u, reactions, U);
  }
  UcsMeasures measure_at(const UcsFrame& f, const Model& m, const std::vector<double>& u,
                         const std::vector<WallReaction>& reactions, double U) const;
  double displacement() const { return U_; }
  int top_wall(const Model& m) const;

  /// The specimen's (on a part: the whole one's, from the partition).
  double width(const Model& m) const;
  double height(const Model& m) const;

private:
  double U_, kw_, row_y_;
};

/// Height of row floor(rows/2) of the triangle packing (rows counted from 0 at the bottom).
double triangle_measure_row_y(double diameter, int rows);

} // namespace bdem
