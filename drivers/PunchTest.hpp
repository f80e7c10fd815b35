#pragma once
// The elastic boundary value problem of Sec. 3.1.2 and 3.2.2 (Fig. 5, 12): a rigid frictionless
// punch narrower than the specimen pressed into its top, the specimen held by frictionless walls
// (the bottom, and optionally the sides). Its displacement field depends on Poisson's ratio, which
// is what makes it a test of a particle model against continuum elasticity (`bdem compare`).
#include <string>
#include <vector>

#include "assembly/DofMap.hpp"
#include "model/Model.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {

struct PunchMeasures {
  double force = 0;           ///< punch reaction per unit thickness, compression positive (N/m)
  double mean_settlement = 0; ///< mean downward displacement of the disks under the punch
  int contacts = 0;           ///< disks the punch acts on
};

class PunchTest {
public:
  /// width, center: the punch's extent in x (center NaN: the specimen's middle); supports: the
  /// walls that hold the specimen, among "bottom", "left", "right".
  PunchTest(double displacement, double wall_kn, double width, double center,
            std::vector<std::string> supports);

  /// Adds the support walls at the specimen's bounds and the punch at its top; the punch acts on
  /// the top disks whose centres lie within [xa, xb] (inclusive).
  void apply(Model& m) const;
  /// Unknowns: rotations unless they carry no stiffness. Without side walls the x-translation is
  /// free: the bottom disk nearest x = W/2 (ties to the smaller x) has its ux pinned, and its
  /// rotation when only the sub-springs hold rotations (ks = 0, dWR > 0).
  DofMap dofs(const Model& m) const;
  /// -1 when side walls hold the specimen and nothing needs pinning in x.
  int pinned_particle(const Model& m) const;
  bool pins_x() const;
  PunchMeasures measure(const Model& m, const std::vector<double>& u,
                        const std::vector<WallReaction>& reactions) const;
  double xa(const Model& m) const;
  double xb(const Model& m) const;
  double displacement() const { return U_; }
  const std::vector<std::string>& supports() const { return supports_; }

private:
  int punch_wall(const Model& m) const;
  double U_, kw_, width_, center_;
  std::vector<std::string> supports_;
};

} // namespace bdem
