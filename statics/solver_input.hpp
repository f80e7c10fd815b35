#pragma once
// What the static solve hands its linear solver besides the load: the model's stiffness as block
// rows with their numbering, the rigid-body modes and a key for reusing the structure (for a
// backend that builds its own matrix), or the layout of an assembled matrix's unknowns. The
// solvers know nothing of particles: the ordering, the modes and what a block is are decided
// here.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "assembly/DofMap.hpp"
#include "model/Model.hpp"
#include "solvers/LinearSolver.hpp"

namespace bdem {

/// The model's block rows (assembly/BlockRows; block p is local particle p) for
/// LinearSolver::factor_blocks. A whole model is numbered along the Hilbert curve through the
/// particles (model/spatial_order), so that each rank's run of it is a compact patch; a rank's
/// part keeps the part's order (owned particles first, named by their ids in the whole model).
/// The near-null space is the rigid-body modes about the centroid of all particles. The model and
/// the DOFs must outlive the solver's call.
BlockSystem block_system(const Model& model, const DofMap& dofs);
/// The same with other rows than the model's stiffness (a preconditioner's stand-in for it, over
/// the same particles and unknowns): their numbering, the rigid-body modes and the key.
BlockSystem block_system(const Model& model, const DofMap& dofs,
                         std::unique_ptr<const BlockRowSource> rows);

/// What the structure built from block_system() depends on: the particles (their order along the
/// curve and the rigid-body modes), the bond graph, the unknowns and the wall contacts.
std::uint64_t structure_key(const Model& model, const DofMap& dofs);

/// The unknowns of StiffnessAssembler's matrix (the DofMap's numbering) for
/// LinearSolver::set_unknown_layout: each one's component of its particle's block and the
/// rigid-body modes. A whole model only.
UnknownLayout unknown_layout(const Model& model, const DofMap& dofs);

/// "3 particles move without deforming any bond or wall spring (floating or floppy); first ids:
/// 390, 391, 392": the particles of a mechanism (ids ascending) as the static solve reports them.
std::string describe_mechanism(const std::vector<long>& particles, std::size_t max_ids = 10);

} // namespace bdem
