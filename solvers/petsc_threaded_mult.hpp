#pragma once
// y = M x for a sequential AIJ matrix on the OpenMP threads. PETSc (Debian's 3.18) multiplies on
// one thread; the matrix-free solve's preconditioner matrix (the stand-in, 57 entries a row)
// is multiplied four times a multigrid cycle by the finest level's smoother, the largest part
// of the cycle, while the rest of bdem runs on every core. Each row is summed by one thread in
// column order, so the result does not depend on the number of threads.
#include <petscmat.h>

namespace bdem {

/// Replaces M's MatMult by the threaded one if M is MATSEQAIJ (true), else leaves it (false).
/// Call after every MatAssemblyEnd: PETSc's assembly sets its own multiply again.
bool use_threaded_mult(Mat M);

/// use_threaded_mult, and also MatMultAdd, MatMultTranspose and MatMultTransposeAdd on the
/// threads: for the particle multigrid's prolongator P (interpolation y += P x, restriction
/// P^T x). The transpose sums the rows in 16 fixed chunks, each into a coarse vector of its own,
/// added in order: the same bits on any number of threads.
bool use_threaded_interpolation(Mat P);

} // namespace bdem
