#pragma once
// The PETSc backend's check for a null space of its own (distributed) matrix, after the
// preconditioner's set-up (PetscSolver::check_for_mechanism, petsc_mechanism_probe.cpp).
#include <vector>

namespace bdem {

/// The names of blocks from every rank, ascending (collective on PETSC_COMM_WORLD).
std::vector<long> gather_ids(const std::vector<long>& mine);

} // namespace bdem
