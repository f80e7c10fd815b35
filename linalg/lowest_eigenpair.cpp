#include "linalg/lowest_eigenpair.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace bdem {
namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    s += a[i] * b[i];
  return s;
}

// v and Av scaled by 1 / ||v||; false for a zero (or non-finite) v.
bool normalise(std::vector<double>& v, std::vector<double>* Av) {
  const double n = std::sqrt(dot(v, v));
  if (!(n > 0) || !std::isfinite(n)) return false;
  for (double& e : v)
    e /= n;
  if (Av)
    for (double& e : *Av)
      e /= n;
  return true;
}

std::vector<double> times(const LinearOperator& A, const std::vector<double>& x) {
  std::vector<double> y(x.size());
  A.apply(x.data(), y.data());
  return y;
}

} // namespace

LowestEigenpair lowest_eigenpair(const LinearOperator& A, const Preconditioner& T,
                                 std::vector<double> start, double tolerance,
                                 double value_tolerance, int max_iterations) {
  constexpr int kSettle = 20;
  double settled_at = INFINITY;
  const auto n = static_cast<std::size_t>(A.size());
  if (start.size() != n) throw std::invalid_argument("lowest_eigenpair: a start of the wrong size");
  LowestEigenpair out;
  std::vector<double> x = std::move(start);
  if (!normalise(x, nullptr)) throw std::invalid_argument("lowest_eigenpair: a zero start");
  std::vector<double> Ax = times(A, x);
  std::vector<double> p, Ap;
  for (int it = 0;; ++it) {
    const double lambda = dot(x, Ax);
    std::vector<double> r(n);
    for (std::size_t i = 0; i < n; ++i)
      r[i] = Ax[i] - lambda * x[i];
    out.value = lambda;
    out.residual = std::sqrt(dot(r, r));
    out.iterations = it;
    // The Rayleigh quotient only falls, and converges as the square of the vector: once it
    // falls by less than value_tolerance in kSettle iterations it is the value to that accuracy
    // even where a cluster of eigenvalues keeps the vector (and the residual) moving within it.
    if (it % kSettle == 0) {
      if (it > 0 && value_tolerance > 0 && settled_at - lambda <= value_tolerance)
        out.settled = true;
      settled_at = lambda;
    }
    if (out.residual <= tolerance || out.settled) {
      out.converged = out.residual <= tolerance;
      break;
    }
    if (it >= max_iterations || !std::isfinite(out.residual)) break;
    std::vector<double> w = T(r);
    if (!normalise(w, nullptr)) break;
    std::vector<double> Aw = times(A, w);
    // Rayleigh-Ritz on the unit columns [x, w, p]; without p when the three are too nearly
    // dependent for the Gram matrix to be trusted (p then restarts from the new step).
    const std::vector<double>* S[3] = {&x, &w, &p};
    const std::vector<double>* AS[3] = {&Ax, &Aw, &Ap};
    Eigen::VectorXd c;
    int m = p.empty() ? 2 : 3;
    for (; m >= 2; --m) {
      Eigen::MatrixXd G(m, m), H(m, m);
      for (int a = 0; a < m; ++a)
        for (int b = 0; b <= a; ++b) {
          G(a, b) = G(b, a) = dot(*S[a], *S[b]);
          H(a, b) = H(b, a) = 0.5 * (dot(*S[a], *AS[b]) + dot(*S[b], *AS[a]));
        }
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> g(G);
      if (g.info() != Eigen::Success || g.eigenvalues()(0) < 1e-10 * g.eigenvalues()(m - 1))
        continue;
      const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ritz(H, G);
      if (ritz.info() != Eigen::Success) continue;
      c = ritz.eigenvectors().col(0); // the lowest Ritz value's
      break;
    }
    if (m < 2) break; // the step adds nothing to x: stalled
    std::vector<double> nx(n, 0.0), nAx(n, 0.0), np(n, 0.0), nAp(n, 0.0);
    for (int a = 0; a < m; ++a)
      for (std::size_t i = 0; i < n; ++i) {
        nx[i] += c(a) * (*S[a])[i];
        nAx[i] += c(a) * (*AS[a])[i];
        if (a > 0) np[i] += c(a) * (*S[a])[i], nAp[i] += c(a) * (*AS[a])[i];
      }
    if (!normalise(nx, &nAx)) break;
    x = std::move(nx);
    // A x afresh now and then: the combination drifts from the operator's action by round-off.
    Ax = it % 16 == 15 ? times(A, x) : std::move(nAx);
    p = std::move(np), Ap = std::move(nAp);
    if (!normalise(p, &Ap)) p.clear(), Ap.clear();
  }
  out.vector = std::move(x);
  return out;
}

} // namespace bdem
