#pragma once
// For the PETSc backend's own files: PETSc error codes to exceptions that carry PETSc's message.
#include <petscsys.h>

namespace bdem {

/// Throws std::runtime_error("PETSc <what>: <PETSc's first message>") when e is an error.
void petsc_check(PetscErrorCode e, const char* what);
/// PETSc is initialised and not yet finalised (objects may be destroyed).
bool petsc_alive();

} // namespace bdem
