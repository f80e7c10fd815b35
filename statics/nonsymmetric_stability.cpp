#include "statics/nonsymmetric_stability.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <random>

#include "assembly/assemble_general.hpp"
#include "solvers/CholmodSolver.hpp"
#include "statics/instability.hpp"

namespace bdem {

namespace {

// (K + K^T) / 2 as a SymmetricMatrix (its lower triangle), its nodes the particles.
SymmetricMatrix symmetric_part(const SparseMatrix& K, const DofMap& dofs) {
  std::vector<long> row, col;
  std::vector<double> value;
  row.reserve(2 * K.nnz()), col.reserve(2 * K.nnz()), value.reserve(2 * K.nnz());
  for (long j = 0; j < K.n; ++j)
    for (long k = K.colptr[j]; k < K.colptr[j + 1]; ++k) {
      const long i = K.rowind[k];
      // a_ij / 2 lands at (max, min): the lower triangle gets both halves of each pair.
      row.push_back(std::max(i, j)), col.push_back(std::min(i, j)),
          value.push_back(K.values[k] / 2);
      if (i == j) value.back() = K.values[k];
    }
  const SparseMatrix L = SparseMatrix::from_triplets(K.n, row, col, value);
  SymmetricMatrix S;
  S.n = L.n, S.colptr = L.colptr, S.rowind = L.rowind, S.values = L.values;
  S.node_ptr = dofs.node_ptr();
  return S;
}

bool factors(const SymmetricMatrix& S) {
  CholmodSolver cholesky("amd");
  try {
    cholesky.analyse(S);
    cholesky.factor(S);
    return true;
  } catch (const SingularSystem&) {
    return false;
  }
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    s += a[k] * b[k];
  return s;
}

} // namespace

NonsymmetricStability nonsymmetric_stability(const SparseMatrix& K, const DofMap& dofs,
                                             const UmfpackSolver& lu, int eigenvalues) {
  NonsymmetricStability s;
  s.symmetric_part_definite = factors(symmetric_part(K, dofs));
  if (s.symmetric_part_definite || K.n == 0) return s;
  // Arnoldi on K^-1 from a fixed start: its largest Ritz values are K's eigenvalues nearest zero.
  const long n = K.n;
  const int m = static_cast<int>(std::min<long>(n, 3L * eigenvalues + 30));
  std::vector<std::vector<double>> V(m + 1);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m + 1, m);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  V[0].resize(n);
  for (double& v : V[0])
    v = normal(rng);
  const double v0 = std::sqrt(dot(V[0], V[0]));
  for (double& v : V[0])
    v /= v0;
  int steps = m;
  for (int j = 0; j < m; ++j) {
    std::vector<double> w = lu.solve(V[j]);
    for (int pass = 0; pass < 2; ++pass) // Gram-Schmidt twice: the basis stays orthonormal
      for (int i = 0; i <= j; ++i) {
        const double h = dot(V[i], w);
        H(i, j) += h;
        for (long k = 0; k < n; ++k)
          w[k] -= h * V[i][k];
      }
    H(j + 1, j) = std::sqrt(dot(w, w));
    if (H(j + 1, j) <=
        1e-14 * H.col(j).norm()) { // an invariant subspace: its Ritz values are exact
      steps = j + 1;
      break;
    }
    V[j + 1] = std::move(w);
    for (double& v : V[j + 1])
      v /= H(j + 1, j);
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> es(H.topLeftCorner(steps, steps));
  struct Ritz {
    std::complex<double> lambda;
    int k;
  };
  std::vector<Ritz> found;
  const double beta = steps < m || steps == n ? 0.0 : H(steps, steps - 1);
  for (int k = 0; k < steps; ++k) {
    const std::complex<double> theta = es.eigenvalues()(k);
    const Eigen::VectorXcd y = es.eigenvectors().col(k).normalized();
    if (std::abs(theta) > 0 && beta * std::abs(y(steps - 1)) <= 1e-8 * std::abs(theta))
      found.push_back({1.0 / theta, k});
  }
  std::sort(found.begin(), found.end(),
            [](const Ritz& a, const Ritz& b) { return std::abs(a.lambda) < std::abs(b.lambda); });
  if (found.size() > static_cast<std::size_t>(eigenvalues)) found.resize(eigenvalues);
  s.eigenvalues_checked = static_cast<int>(found.size());
  if (found.empty()) return s;
  const auto lowest =
      std::min_element(found.begin(), found.end(), [](const Ritz& a, const Ritz& b) {
        return a.lambda.real() < b.lambda.real();
      });
  s.lowest_real = lowest->lambda.real(), s.lowest_imag = lowest->lambda.imag();
  const Eigen::VectorXcd y = es.eigenvectors().col(lowest->k);
  s.mode.assign(n, 0.0);
  for (int i = 0; i < steps; ++i)
    for (long k = 0; k < n; ++k)
      s.mode[k] += (y(i) * V[i][k]).real();
  return s;
}

std::string NonsymmetricStability::describe() const {
  char buf[256];
  if (symmetric_part_definite)
    return "stable: the symmetric part of K is positive definite, so every eigenvalue of K has a "
           "positive real part";
  std::snprintf(buf, sizeof buf,
                "%s: the symmetric part of K is not definite; of K's %d eigenvalues nearest zero "
                "the lowest real part is %.6g",
                lowest_real < 0 ? "unstable" : "stable as far as tested", eigenvalues_checked,
                lowest_real);
  return buf;
}

std::string describe_nonsymmetric_instability(const Model& m, const DofMap& dofs,
                                              const NonsymmetricStability& s) {
  const ModePlaces w = mode_places(m, dofs.node_ptr(), s.mode);
  char buf[512];
  if (s.lowest_imag != 0)
    std::snprintf(buf, sizeof buf, "%.4g%+.4gi", s.lowest_real, s.lowest_imag);
  else
    std::snprintf(buf, sizeof buf, "%.4g", s.lowest_real);
  std::string out = std::string("the non-symmetric stiffness has an eigenvalue with a negative "
                                "real part (") +
                    buf;
  std::snprintf(buf, sizeof buf,
                ", %.3g kn): the model is unstable, its mode lives on the faces %.0f%%, "
                "edges %.0f%%, corners %.0f%%, interior %.0f%% (of its squared amplitude)",
                s.lowest_real / m.law.kn, 100 * w.faces, 100 * w.edges, 100 * w.corners,
                100 * w.interior);
  out += buf;
  if (w.largest >= 0 && m.particles.is_3d()) {
    const auto p = static_cast<std::size_t>(w.largest);
    std::snprintf(buf, sizeof buf, "; it moves particle %ld at (%g, %g, %g) most", w.largest,
                  m.particles.x[p], m.particles.y[p], m.particles.z[p]);
    out += buf;
  }
  if (m.law.ks < 0 && m.law.kn > 0 && dofs.size() <= 30000) {
    Model trial = m;
    const auto stable = [&](double r) {
      trial.law.ks = r * m.law.kn;
      const SparseMatrix K = assemble_general(trial, dofs);
      UmfpackSolver lu;
      try {
        lu.factor(K);
      } catch (const SingularSystem&) {
        return false; // on the crossing itself
      }
      return !nonsymmetric_stability(K, dofs, lu).unstable();
    };
    double fails = m.law.ks / m.law.kn, works = 0;
    if (stable(works) && !stable(fails)) {
      while (works - fails > 1e-3)
        (stable(0.5 * (works + fails)) ? works : fails) = 0.5 * (works + fails);
      std::snprintf(buf, sizeof buf,
                    ". This model is stable for ks/kn above %.3f (bonds.ks_ratio; it has %.4f)",
                    works, m.law.ks / m.law.kn);
      out += buf;
    }
  } else if (m.law.ks < 0) {
    std::snprintf(buf, sizeof buf,
                  ". Its shear stiffness is negative (ks/kn = %.4f, bonds.ks_ratio): raise it",
                  m.law.ks / m.law.kn);
    out += buf;
  }
  return out;
}

} // namespace bdem
