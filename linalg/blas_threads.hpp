#pragma once
// How many threads the BLAS (OpenBLAS behind libblas.so.3) may use.
//
// OpenBLAS's worker threads do not sleep when a call ends: they spin (sched_yield) for a while,
// waiting for the next one. Between BLAS calls bdem runs its own OpenMP loops on the same cores,
// and a spinning BLAS thread takes a core from them. Measured on the paper's 200,000-particle
// DLSM block (matrix-free PETSc CG, a few small BLAS calls in the coarse levels), quiet machine:
// 10.6-13.1 s wall and 2.8-5.0 s of system time with OpenBLAS's default two threads, 8.5-9.8 s
// and 0.65 s with one. Only a big sparse Cholesky factorisation (dense supernodes, ~1e11 flops
// and more) gains from BLAS threads, so the process runs the BLAS on one thread and
// `BlasThreads` raises it for such work.
//
// Looked up at run time (dlsym), so any other BLAS behind libblas.so.3 still works, with its own
// threading; nothing here is linked against OpenBLAS.

namespace bdem {

/// From now on the BLAS runs on one thread, except inside `BlasThreads` for large work. Does
/// nothing when the user chose a count (OPENBLAS_NUM_THREADS or GOTO_NUM_THREADS set) or when
/// the BLAS is not OpenBLAS. Call once at the start of a program (the CLI, the Python module).
void blas_serial_by_default();

/// The number of threads OpenBLAS started with (its default: the cores, or the user's
/// OPENBLAS_NUM_THREADS); 0 when the BLAS is not OpenBLAS.
int blas_thread_budget();

/// While alive: the BLAS on all its threads for work of at least `large_flops` (a factorisation
/// whose dense blocks pay for the wake-ups), on one thread below. The count before is restored.
class BlasThreads {
public:
  static constexpr double large_flops = 1e11;
  explicit BlasThreads(double flops);
  ~BlasThreads();
  BlasThreads(const BlasThreads&) = delete;
  BlasThreads& operator=(const BlasThreads&) = delete;

private:
  int saved_ = 0;
};

} // namespace bdem
