#pragma once
// What every static solve does around its linear solve, whichever backend and operator: the
// wall load, and the checks and measures of the answer against the interactions' own action.
#include <vector>

#include "assembly/DofMap.hpp"
#include "model/Model.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {

/// ||v||_2.
double norm(const std::vector<double>& v);

/// The load of the prescribed wall displacements (and gravity) on the unknowns; a ModelError
/// when nothing loads the model.
std::vector<double> static_load(const Model& model, const DofMap& dofs);

/// After a solve x of K x = f: r.u (full), the wall reactions and r.force_residual (the largest
/// net force on an unknown from the interactions' action over the largest load); a ModelError
/// for non-finite displacements.
void finish_static(const Model& model, const DofMap& dofs, const std::vector<double>& f,
                   const std::vector<double>& x, StaticResult& r);

} // namespace bdem
