#include "linalg/blas_threads.hpp"

#include <cstdlib>
#include <dlfcn.h>

namespace bdem {
namespace {

using GetThreads = int (*)();
using SetThreads = void (*)(int);

struct OpenBlas {
  GetThreads get = nullptr;
  SetThreads set = nullptr;
  int budget = 0; ///< the count it started with, before bdem changed it
  OpenBlas() {
    get = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    if (!get || !set)
      get = nullptr, set = nullptr;
    else
      budget = get();
  }
};

OpenBlas& openblas() {
  static OpenBlas b; // first use: before any change, so `budget` is OpenBLAS's own count
  return b;
}

} // namespace

void blas_serial_by_default() {
  OpenBlas& b = openblas();
  if (!b.set || std::getenv("OPENBLAS_NUM_THREADS") || std::getenv("GOTO_NUM_THREADS")) return;
  b.set(1);
}

int blas_thread_budget() {
  return openblas().budget;
}

BlasThreads::BlasThreads(double flops) {
  OpenBlas& b = openblas();
  if (!b.set) return;
  const int want = flops >= large_flops ? b.budget : 1;
  saved_ = b.get();
  if (want != saved_) b.set(want);
}

BlasThreads::~BlasThreads() {
  OpenBlas& b = openblas();
  if (b.set && saved_ > 0 && b.get() != saved_) b.set(saved_);
}

} // namespace bdem
