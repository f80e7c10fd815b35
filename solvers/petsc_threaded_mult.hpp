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

} // namespace bdem
