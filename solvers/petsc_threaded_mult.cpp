#include "solvers/petsc_threaded_mult.hpp"

#include <algorithm>
#include <vector>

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

// y = z + M x (z may be y): row by row, as threaded_mult.
PetscErrorCode threaded_mult_add(Mat M, Vec x, Vec z, Vec y) {
  PetscFunctionBeginUser;
  PetscInt n = 0;
  const PetscInt *ia = nullptr, *ja = nullptr;
  PetscBool done = PETSC_FALSE;
  PetscCall(MatGetRowIJ(M, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done));
  PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "threaded MatMultAdd: no row structure");
  const PetscScalar *a = nullptr, *xa = nullptr, *za = nullptr;
  PetscScalar* ya = nullptr;
  PetscCall(MatSeqAIJGetArrayRead(M, &a));
  PetscCall(VecGetArrayRead(x, &xa));
  if (z != y) PetscCall(VecGetArrayRead(z, &za));
  PetscCall(VecGetArray(y, &ya));
  const PetscScalar* base = z != y ? za : ya;
#pragma omp parallel for schedule(static) if (n > 4096)
  for (PetscInt r = 0; r < n; ++r) {
    PetscScalar s = 0;
    for (PetscInt e = ia[r]; e < ia[r + 1]; ++e)
      s += a[e] * xa[ja[e]];
    ya[r] = base[r] + s;
  }
  PetscCall(VecRestoreArray(y, &ya));
  if (z != y) PetscCall(VecRestoreArrayRead(z, &za));
  PetscCall(VecRestoreArrayRead(x, &xa));
  PetscCall(MatSeqAIJRestoreArrayRead(M, &a));
  PetscCall(PetscLogFlops(2.0 * static_cast<PetscLogDouble>(ia[n])));
  PetscCall(MatRestoreRowIJ(M, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done));
  PetscFunctionReturn(0);
}

// y = z + M^T x (z may be y, or none: y = M^T x). The rows go in kChunks fixed chunks, each
// summing into a coarse vector of its own, and the chunks are added in order: the same bits on
// any number of threads. Made for the multigrid's restriction, where M^T is short (the coarse
// rows) and the chunks' vectors cost little beside M.
constexpr int kChunks = 16;
PetscErrorCode transpose_add(Mat M, Vec x, Vec z, Vec y) {
  PetscFunctionBeginUser;
  PetscInt n = 0, cols = 0;
  PetscCall(MatGetSize(M, nullptr, &cols));
  const PetscInt *ia = nullptr, *ja = nullptr;
  PetscBool done = PETSC_FALSE;
  PetscCall(MatGetRowIJ(M, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done));
  PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "threaded MatMultTranspose: no row structure");
  const PetscScalar *a = nullptr, *xa = nullptr, *za = nullptr;
  PetscScalar* ya = nullptr;
  PetscCall(MatSeqAIJGetArrayRead(M, &a));
  PetscCall(VecGetArrayRead(x, &xa));
  if (z && z != y) PetscCall(VecGetArrayRead(z, &za));
  PetscCall(VecGetArray(y, &ya));
  std::vector<PetscScalar> part(static_cast<std::size_t>(kChunks) * cols);
#pragma omp parallel if (n > 4096)
  {
#pragma omp for schedule(static)
    for (int c = 0; c < kChunks; ++c) {
      PetscScalar* to = &part[static_cast<std::size_t>(c) * cols];
      std::fill(to, to + cols, 0.0);
      const PetscInt r0 = n * c / kChunks, r1 = n * (c + 1) / kChunks;
      for (PetscInt r = r0; r < r1; ++r) {
        const PetscScalar xr = xa[r];
        for (PetscInt e = ia[r]; e < ia[r + 1]; ++e)
          to[ja[e]] += a[e] * xr;
      }
    }
#pragma omp for schedule(static)
    for (PetscInt j = 0; j < cols; ++j) {
      PetscScalar s = z ? (z != y ? za[j] : ya[j]) : 0.0;
      for (int c = 0; c < kChunks; ++c)
        s += part[static_cast<std::size_t>(c) * cols + j];
      ya[j] = s;
    }
  }
  PetscCall(VecRestoreArray(y, &ya));
  if (z && z != y) PetscCall(VecRestoreArrayRead(z, &za));
  PetscCall(VecRestoreArrayRead(x, &xa));
  PetscCall(MatSeqAIJRestoreArrayRead(M, &a));
  PetscCall(PetscLogFlops(2.0 * static_cast<PetscLogDouble>(ia[n])));
  PetscCall(MatRestoreRowIJ(M, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done));
  PetscFunctionReturn(0);
}
PetscErrorCode threaded_mult_transpose(Mat M, Vec x, Vec y) {
  return transpose_add(M, x, nullptr, y);
}
PetscErrorCode threaded_mult_transpose_add(Mat M, Vec x, Vec z, Vec y) {
  return transpose_add(M, x, z, y);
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

bool use_threaded_interpolation(Mat P) {
  if (!use_threaded_mult(P)) return false;
  petsc_check(
      MatSetOperation(P, MATOP_MULT_ADD, reinterpret_cast<void (*)(void)>(threaded_mult_add)),
      "MatSetOperation");
  petsc_check(MatSetOperation(P, MATOP_MULT_TRANSPOSE,
                              reinterpret_cast<void (*)(void)>(threaded_mult_transpose)),
              "MatSetOperation");
  petsc_check(MatSetOperation(P, MATOP_MULT_TRANSPOSE_ADD,
                              reinterpret_cast<void (*)(void)>(threaded_mult_transpose_add)),
              "MatSetOperation");
  return true;
}

} // namespace bdem
