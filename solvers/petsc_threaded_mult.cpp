#include "solvers/petsc_threaded_mult.hpp"

#include "parallel/petsc_check.hpp"

namespace bdem {
namespace {

PetscErrorCode threaded_mult(Mat M, Vec x, Vec y) {
  PetscFunctionBeginUser;
  PetscInt n = 0;
  const PetscInt *ia = nullptr, *ja = nullptr;
  PetscBool done = PETSC_FALSE;
  // The matrix's own arrays (no copy for AIJ without a shift or symmetrisation).
  PetscCall(MatGetRowIJ(M, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done));
  PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "threaded MatMult: no row structure");
  const PetscScalar *a = nullptr, *xa = nullptr;
  PetscScalar* ya = nullptr;
  PetscCall(MatSeqAIJGetArrayRead(M, &a));
  PetscCall(VecGetArrayRead(x, &xa));
  PetscCall(VecGetArrayWrite(y, &ya));
#pragma omp parallel for schedule(static) if (n > 4096)
  for (PetscInt r = 0; r < n; ++r) {
    PetscScalar s = 0;
    for (PetscInt e = ia[r]; e < ia[r + 1]; ++e)
      s += a[e] * xa[ja[e]];
    ya[r] = s;
  }
  PetscCall(VecRestoreArrayWrite(y, &ya));
  PetscCall(VecRestoreArrayRead(x, &xa));
  PetscCall(MatSeqAIJRestoreArrayRead(M, &a));
  PetscCall(PetscLogFlops(2.0 * static_cast<PetscLogDouble>(ia[n]) - n));
  PetscCall(MatRestoreRowIJ(M, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done));
  PetscFunctionReturn(0);
}

} // namespace

bool use_threaded_mult(Mat M) {
  PetscBool seqaij = PETSC_FALSE;
  petsc_check(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(M), MATSEQAIJ, &seqaij),
              "MatGetType");
  if (!seqaij) return false;
  petsc_check(MatSetOperation(M, MATOP_MULT, reinterpret_cast<void (*)(void)>(threaded_mult)),
              "MatSetOperation");
  return true;
}

} // namespace bdem
