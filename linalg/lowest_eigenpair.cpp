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

namespace {

using Columns = std::vector<std::vector<double>>;

// The coefficients B (columns of S times B) of an orthonormal basis of span S from the Gram
// matrix G = S^T S: scaled to a unit diagonal, then G's eigenvectors over the square roots of
// their eigenvalues, leaving out directions below drop times the largest (SVQB).
Eigen::MatrixXd orthonormal_coefficients(const Eigen::MatrixXd& G, double drop) {
  const Eigen::Index m = G.rows();
  Eigen::VectorXd d(m);
  for (Eigen::Index i = 0; i < m; ++i)
    d(i) = G(i, i) > 0 ? 1.0 / std::sqrt(G(i, i)) : 0.0;
  const Eigen::MatrixXd Gs = d.asDiagonal() * G * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e(Gs);
  if (e.info() != Eigen::Success) return {};
  const double top = e.eigenvalues()(m - 1);
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < m; ++i)
    if (e.eigenvalues()(i) > drop * top) keep.push_back(i);
  Eigen::MatrixXd B(m, static_cast<Eigen::Index>(keep.size()));
  for (std::size_t j = 0; j < keep.size(); ++j)
    B.col(static_cast<Eigen::Index>(j)) =
        d.asDiagonal() * e.eigenvectors().col(keep[j]) / std::sqrt(e.eigenvalues()(keep[j]));
  return B;
}

// sum_a S[a] Y(a, j) for each column j of Y, the rows from `first` on only.
Columns combine(const std::vector<const std::vector<double>*>& S, const Eigen::MatrixXd& Y,
                Eigen::Index first) {
  const std::size_t n = S.empty() ? 0 : S[0]->size();
  Columns out(static_cast<std::size_t>(Y.cols()), std::vector<double>(n, 0.0));
  for (Eigen::Index j = 0; j < Y.cols(); ++j)
    for (Eigen::Index a = first; a < Y.rows(); ++a) {
      const double c = Y(a, j);
      const std::vector<double>& s = *S[static_cast<std::size_t>(a)];
      std::vector<double>& o = out[static_cast<std::size_t>(j)];
      for (std::size_t i = 0; i < n; ++i)
        o[i] += c * s[i];
    }
  return out;
}

} // namespace

LowestEigenpair lowest_eigenpair_block(const LinearOperator& A, const Preconditioner& T,
                                       std::vector<std::vector<double>> starts, double tolerance,
                                       double value_tolerance, int max_iterations,
                                       std::vector<std::vector<double>>* block) {
  constexpr int kSettle = 20;
  constexpr double kDrop = 1e-12;
  const auto n = static_cast<std::size_t>(A.size());
  const auto k = static_cast<Eigen::Index>(starts.size());
  if (k < 1) throw std::invalid_argument("lowest_eigenpair_block: no start");
  for (const auto& s : starts)
    if (s.size() != n)
      throw std::invalid_argument("lowest_eigenpair_block: a start of the wrong size");
  LowestEigenpair out;
  // X orthonormal, with AX, from the starts.
  Columns X = std::move(starts), AX, P, AP;
  {
    for (const auto& x : X)
      AX.push_back(times(A, x));
    Eigen::MatrixXd G(k, k);
    for (Eigen::Index a = 0; a < k; ++a)
      for (Eigen::Index b = 0; b <= a; ++b)
        G(a, b) = G(b, a) = dot(X[a], X[b]);
    const Eigen::MatrixXd B = orthonormal_coefficients(G, kDrop);
    if (B.cols() < k) throw std::invalid_argument("lowest_eigenpair_block: dependent starts");
    std::vector<const std::vector<double>*> S, AS;
    for (Eigen::Index a = 0; a < k; ++a)
      S.push_back(&X[a]), AS.push_back(&AX[a]);
    Columns nX = combine(S, B, 0), nAX = combine(AS, B, 0);
    X = std::move(nX), AX = std::move(nAX);
  }
  double settled_at = INFINITY;
  for (int it = 0;; ++it) {
    // Ritz values of X (the Rayleigh-Ritz below leaves X orthonormal and H(X) diagonal up to
    // round-off: the values are the diagonal) and the residuals.
    Columns R(static_cast<std::size_t>(k), std::vector<double>(n));
    std::vector<double> lambda(static_cast<std::size_t>(k));
    for (Eigen::Index j = 0; j < k; ++j) {
      lambda[j] = dot(X[j], AX[j]);
      for (std::size_t i = 0; i < n; ++i)
        R[j][i] = AX[j][i] - lambda[j] * X[j][i];
    }
    out.value = lambda[0];
    out.residual = std::sqrt(dot(R[0], R[0]));
    out.iterations = it;
    if (it % kSettle == 0) {
      if (it > 0 && value_tolerance > 0 && settled_at - lambda[0] <= value_tolerance)
        out.settled = true;
      settled_at = lambda[0];
    }
    if (out.residual <= tolerance || out.settled) {
      out.converged = out.residual <= tolerance;
      break;
    }
    if (it >= max_iterations || !std::isfinite(out.residual)) break;
    Columns W, AW;
    for (Eigen::Index j = 0; j < k; ++j) {
      std::vector<double> w = T(R[j]);
      if (!normalise(w, nullptr)) continue; // a converged column adds nothing
      AW.push_back(times(A, w));
      W.push_back(std::move(w));
    }
    // Rayleigh-Ritz on [X, W, P]; without P when the basis it gives cannot hold k vectors.
    Eigen::MatrixXd Y;
    std::vector<const std::vector<double>*> S, AS;
    for (bool with_p : {true, false}) {
      if (with_p && P.empty()) continue;
      S.clear(), AS.clear();
      for (Eigen::Index j = 0; j < k; ++j)
        S.push_back(&X[j]), AS.push_back(&AX[j]);
      for (std::size_t j = 0; j < W.size(); ++j)
        S.push_back(&W[j]), AS.push_back(&AW[j]);
      if (with_p)
        for (std::size_t j = 0; j < P.size(); ++j)
          S.push_back(&P[j]), AS.push_back(&AP[j]);
      const auto m = static_cast<Eigen::Index>(S.size());
      Eigen::MatrixXd G(m, m), H(m, m);
      for (Eigen::Index a = 0; a < m; ++a)
        for (Eigen::Index b = 0; b <= a; ++b) {
          G(a, b) = G(b, a) = dot(*S[a], *S[b]);
          H(a, b) = H(b, a) = 0.5 * (dot(*S[a], *AS[b]) + dot(*S[b], *AS[a]));
        }
      const Eigen::MatrixXd B = orthonormal_coefficients(G, kDrop);
      if (B.cols() < k) continue;
      const Eigen::MatrixXd Hq = B.transpose() * H * B;
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz(0.5 * (Hq + Hq.transpose()));
      if (ritz.info() != Eigen::Success) continue;
      Y = B * ritz.eigenvectors().leftCols(k); // the k lowest Ritz vectors' coefficients in S
      break;
    }
    if (Y.size() == 0) break; // the step adds nothing to X: stalled
    Columns nX = combine(S, Y, 0), nP = combine(S, Y, k), nAP = combine(AS, Y, k);
    // A X afresh now and then: the combination drifts from the operator's action by round-off.
    Columns nAX;
    if (it % 16 == 15) {
      for (const auto& x : nX)
        nAX.push_back(times(A, x));
    } else {
      nAX = combine(AS, Y, 0);
    }
    X = std::move(nX), AX = std::move(nAX), P.clear(), AP.clear();
    for (std::size_t j = 0; j < nP.size(); ++j)
      if (normalise(nP[j], &nAP[j])) P.push_back(std::move(nP[j])), AP.push_back(std::move(nAP[j]));
  }
  out.vector = X[0];
  if (!normalise(out.vector, nullptr)) out.vector = X[0];
  if (block) *block = std::move(X);
  return out;
}

} // namespace bdem
