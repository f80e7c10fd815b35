#pragma once
// The 3D UCS's static solve under mpirun (the DLSM's energy reading, solver.type = "petsc", the
// assembled operator or the matrix-free one): every rank holds the whole lattice (cheap and
// deterministic), owns a slab of whole lattice planes across its longest axis and solves on its
// part with dlsm_halo_layers (3) bond layers of ghosts, each rank its owned block rows (assembled
// or applied); the displacements are then gathered to every rank, so that the readings and the
// outputs are the whole model's, as on one process.
#include "assembly/DofMap.hpp"
#include "io/CaseFile.hpp"
#include "model/Model.hpp"
#include "solvers/LinearSolver.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {

/// CaseError, naming the key, for what a 3D UCS under mpirun does not run: a packing other than
/// the cubic lattice, the pair reading (UMFPACK), a solver other than PETSc. Nothing on one rank.
void refuse_ucs3d_under_mpirun(const CaseConfig& c);

/// The solve of `whole` by the ranks' parts; the result is the whole model's: u over all
/// particles (on every rank), the reactions and residuals over all ranks.
StaticResult solve_ucs3d_by_parts(const CaseConfig& c, const Model& whole, const DofMap& dofs,
                                  LinearSolver& solver);

} // namespace bdem
