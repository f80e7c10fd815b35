#pragma once
// A linear static solve whose stiffness need not be symmetric (the DLSM's pair reading of
// Eq. 28): K from assembly/assemble_general (both triangles), the wall load as the symmetric
// solve takes it, UMFPACK's LU. The same loads and pins as solve_static give the same answer for a
// symmetric law (tested against CHOLMOD); the answer is checked by the true residual of the
// interactions' action, not only by the assembled matrix's.
#include "assembly/DofMap.hpp"
#include "model/Model.hpp"
#include "solvers/UmfpackSolver.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {

/// K u = f over the unknowns of `dofs`. ModelError when nothing loads the model, or when the net
/// force on a free DOF from the interactions' action (residual_forces) exceeds 1e-8 of the
/// largest load; SingularSystem (from the solver) when the pins leave a null space. No mechanism
/// diagnosis here: a singular K is refused as such.
/// r.solver = "umfpack".
StaticResult solve_static_nonsymmetric(const Model& model, const DofMap& dofs,
                                       UmfpackSolver& solver);

} // namespace bdem
