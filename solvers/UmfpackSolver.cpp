#include "solvers/UmfpackSolver.hpp"

#include <umfpack.h>

#include "linalg/blas_threads.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace bdem {
namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
std::string status_text(double status) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "UMFPACK status %d", static_cast<int>(status));
  return buf;
}
double norm(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x * x;
  return std::sqrt(s);
}
} // namespace

UmfpackSolver::UmfpackSolver(double rcond_min, double tolerance)
    : rcond_min_(rcond_min), tolerance_(tolerance) {
  stats_.ordering = "colamd";
}

UmfpackSolver::~UmfpackSolver() {
  release();
}

void UmfpackSolver::release() {
  if (numeric_) umfpack_dl_free_numeric(&numeric_);
  if (symbolic_) umfpack_dl_free_symbolic(&symbolic_);
  numeric_ = symbolic_ = nullptr;
}

void UmfpackSolver::analyse(const SparseMatrix& A) {
  release();
  if (A.n <= 0) throw std::invalid_argument("UmfpackSolver: an empty matrix");
  const auto t0 = Clock::now();
  double info[UMFPACK_INFO];
  const long status = umfpack_dl_symbolic(A.n, A.n, A.colptr.data(), A.rowind.data(),
                                          A.values.data(), &symbolic_, nullptr, info);
  if (status != UMFPACK_OK) {
    symbolic_ = nullptr;
    throw std::runtime_error("UMFPACK could not analyse the " + std::to_string(A.n) + " x " +
                             std::to_string(A.n) + " matrix (" + status_text(info[0]) + ")");
  }
  flops_estimate_ = info[UMFPACK_FLOPS_ESTIMATE];
  analysed_colptr_ = A.colptr;
  analysed_rowind_ = A.rowind;
  stats_.analyse_seconds += seconds_since(t0);
  ++stats_.analyses;
}

void UmfpackSolver::factor(const SparseMatrix& A) {
  if (!symbolic_ || A.colptr != analysed_colptr_ || A.rowind != analysed_rowind_) analyse(A);
  if (numeric_) umfpack_dl_free_numeric(&numeric_), numeric_ = nullptr;
  const BlasThreads blas(flops_estimate_);
  const auto t0 = Clock::now();
  double info[UMFPACK_INFO];
  const long status = umfpack_dl_numeric(A.colptr.data(), A.rowind.data(), A.values.data(),
                                         symbolic_, &numeric_, nullptr, info);
  stats_.factor_seconds += seconds_since(t0);
  rcond_ = info[UMFPACK_RCOND];
  if (status == UMFPACK_WARNING_singular_matrix) {
    umfpack_dl_free_numeric(&numeric_), numeric_ = nullptr;
    throw SingularSystem("the non-symmetric system is singular: its LU factor has a zero pivot "
                         "(a mechanism, or an unstable law)",
                         -1);
  }
  if (status != UMFPACK_OK) {
    if (numeric_) umfpack_dl_free_numeric(&numeric_), numeric_ = nullptr;
    throw std::runtime_error("UMFPACK could not factor the matrix (" + status_text(info[0]) + ")");
  }
  if (!(rcond_ >= rcond_min_)) {
    umfpack_dl_free_numeric(&numeric_), numeric_ = nullptr;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3e (below %.1e)", rcond_, rcond_min_);
    throw SingularSystem(std::string("the non-symmetric system is numerically singular: "
                                     "reciprocal condition estimate ") +
                             buf,
                         -1);
  }
  A_ = A;
  stats_.factor_nnz = info[UMFPACK_LNZ] + info[UMFPACK_UNZ] - A.n; // the diagonal once
  stats_.factor_flops = info[UMFPACK_FLOPS];
}

std::vector<double> UmfpackSolver::solve(const std::vector<double>& b) const {
  if (!numeric_) throw std::logic_error("UmfpackSolver::solve before a successful factor()");
  if (static_cast<long>(b.size()) != A_.n)
    throw std::invalid_argument("UmfpackSolver::solve: a right-hand side of " +
                                std::to_string(b.size()) + " for " + std::to_string(A_.n) +
                                " unknowns");
  const auto t0 = Clock::now();
  std::vector<double> x(b.size(), 0.0);
  double info[UMFPACK_INFO];
  const long status =
      umfpack_dl_solve(UMFPACK_A, A_.colptr.data(), A_.rowind.data(), A_.values.data(), x.data(),
                       b.data(), numeric_, nullptr, info);
  stats_.solve_seconds += seconds_since(t0);
  if (status != UMFPACK_OK)
    throw SolveFailed("UMFPACK's solve failed (" + status_text(info[0]) + ")");
  // bdem's own check of the answer: the true residual.
  std::vector<double> r = A_.multiply(x);
  for (std::size_t i = 0; i < r.size(); ++i)
    r[i] = b[i] - r[i];
  const double nb = norm(b);
  stats_.residual = nb > 0 ? norm(r) / nb : norm(r);
  if (!(stats_.residual <= tolerance_)) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "||b - A x|| / ||b|| = %.3e above %.1e", stats_.residual,
                  tolerance_);
    throw SolveFailed(std::string("UMFPACK's answer fails the residual check: ") + buf);
  }
  return x;
}

} // namespace bdem
