#pragma once
// The global stiffness of a model's interactions as a general sparse matrix, both triangles, for
// any interaction, symmetric or not (the DLSM's pair reading of Eq. 28 is not). The unknowns are
// a DofMap's, as for StiffnessAssembler: pinned and eliminated components have no row or column.
// Only the blocks of a tuple's tangent that are not zero enter the pattern (the pair reading's
// tangent has rows at the bond's two particles only), so the pattern is that of the values.
#include "assembly/DofMap.hpp"
#include "linalg/SparseMatrix.hpp"
#include "model/Model.hpp"

namespace bdem {

/// K over the unknowns of `dofs` from model_interactions(m): column c holds d(internal force of
/// the row's unknown) / d(unknown c), the tangents summed.
SparseMatrix assemble_general(const Model& m, const DofMap& dofs);

} // namespace bdem
