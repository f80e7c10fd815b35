#pragma once
// The stiffness K of a model whose law is linear (the DLSM's energy reading: small strain, the
// forces the gradient of a quadratic energy), applied without assembling it: y = K x is the
// internal force at displacements x, from the law's own dynamic part (interactions/dlsm_dynamics:
// its four passes over contiguous arrays, the fastest evaluation of the law there is) plus the
// wall springs' tangents, over the unknowns of a DofMap (pinned and eliminated components are
// zero in x and left out of y). The assembled K of the DLSM has hundreds of non-zeros per row
// (each particle couples to every particle within about three bonds); this holds the clouds and
// the bonds only.
#include <memory>
#include <vector>

#include "assembly/DofMap.hpp"
#include "interactions/Interaction.hpp"
#include "interactions/wall_spring.hpp"
#include "linalg/LinearOperator.hpp"
#include "model/Model.hpp"

namespace bdem {

/// Whether `m`'s law gives its stiffness by its action (a linear law with a dynamic part that is
/// the gradient of its energy): the DLSM's energy reading, on a whole model or on a rank's part
/// with dlsm_halo_layers of ghosts (its action is then right on the owned particles; the ghosts'
/// rows are another rank's). The reason when not.
bool matrix_free_law(const Model& m, std::string* why = nullptr);

class MatrixFreeStiffness final : public LinearOperator {
public:
  /// Holds on to both: they must outlive it. std::invalid_argument unless matrix_free_law(m) and
  /// the DofMap is over m's particles and layout.
  MatrixFreeStiffness(const Model& m, const DofMap& dofs);

  long size() const override { return dofs_.size(); }
  void apply(const double* x, double* y) const override;
  /// K u on full vectors of the layout (3 components per particle, every one read as given):
  /// the bonds' internal forces at u plus the wall springs' tangents times u (no wall load).
  void apply_full(const double* u, double* r) const;

private:
  const Model& m_;
  const DofMap& dofs_;
  int nc_;
  std::unique_ptr<DynamicBonds> bonds_; // update() is the action; its state is scratch
  WallSprings walls_;
  mutable std::vector<double> soa_[3], full_in_, full_out_;
};

} // namespace bdem
