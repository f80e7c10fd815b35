#include "solvers/diagnose_mechanism.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace bdem {
namespace {
double dot(const std::vector<double>& a, const std::vector<double>& b) {
  return std::inner_product(a.begin(), a.end(), b.begin(), 0.0);
}

bool factors(LinearSolver& solver, const SymmetricMatrix& A, double shift) {
  try {
    solver.factor(A, shift);
    return true;
  } catch (const SingularSystem&) {
    return false;
  }
}

// Ks + sigma I fails to factor at sigma = 1e-10: find a shift just above -lambda_min. The
// eigenvalues of the unit-diagonal Ks lie within 1 +- (its largest off-diagonal row sum)
// (Gershgorin), so a shift past that always factors. Returns 0 when none did (a backend that
// cannot tell a failed factorisation, or a matrix that is not finite).
double shift_above_lowest(const SymmetricMatrix& Ks, LinearSolver& solver) {
  std::vector<double> row(Ks.n, 0.0);
  for (long c = 0; c < Ks.n; ++c)
    for (long k = Ks.colptr[c]; k < Ks.colptr[c + 1]; ++k)
      if (Ks.rowind[k] != c)
        row[c] += std::abs(Ks.values[k]), row[Ks.rowind[k]] += std::abs(Ks.values[k]);
  const double bound = 1 + *std::max_element(row.begin(), row.end());
  double fails = 1e-10, works = 0;
  for (double s = 1e-8; s <= 4 * bound; s *= 10) {
    if (factors(solver, Ks, s)) {
      works = s;
      break;
    }
    fails = s;
  }
  if (works == 0) return 0;
  // Bisect (geometrically) to within 1% of sigma*: inverse iteration at the shift then
  // separates the unstable mode from every other by the gaps between their shifted eigenvalues.
  while (works > 1.01 * fails) {
    const double mid = std::sqrt(works * fails);
    (factors(solver, Ks, mid) ? works : fails) = mid;
  }
  solver.factor(Ks, works); // leave the solver holding the factor inverse iteration uses
  return works;
}
} // namespace

Mechanism diagnose_mechanism(const SymmetricMatrix& K, LinearSolver& solver) {
  Mechanism m;
  const auto d = K.diagonal();
  // A DOF with no stiffness at all is a mechanism by itself.
  for (long p = 0; p < K.nodes(); ++p)
    for (long k = K.node_ptr[p]; k < K.node_ptr[p + 1]; ++k)
      if (!(d[k] > 0)) {
        m.nodes.push_back(p);
        break;
      }
  if (!m.nodes.empty()) {
    m.found = true;
    return m;
  }
  // Work on the unit-diagonal matrix S K S, S = diag(K)^-1/2, so the verdict does not depend on
  // units (rotations against translations, tiny against huge particles).
  SymmetricMatrix Ks = K;
  std::vector<double> s(K.n);
  for (long k = 0; k < K.n; ++k)
    s[k] = 1 / std::sqrt(d[k]);
  for (long c = 0; c < K.n; ++c)
    for (long k = K.colptr[c]; k < K.colptr[c + 1]; ++k)
      Ks.values[k] *= s[c] * s[K.rowind[k]];
  const bool definite = factors(solver, Ks, 1e-10);
  if (!definite) {
    if (shift_above_lowest(Ks, solver) == 0) return m; // nothing to say: the caller reports
    m.indefinite = true;
  }
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> x(K.n);
  for (auto& v : x)
    v = U(rng);
  // Each pass multiplies the separation by lambda_min / sigma (or, shifted past an unstable
  // mode, by (lambda_min + sigma) / (lambda_next + sigma)).
  for (int it = 0; it < (definite ? 3 : 8); ++it) {
    x = solver.solve(x);
    const double nx = std::sqrt(dot(x, x));
    for (auto& v : x)
      v /= nx;
  }
  m.rayleigh = dot(x, Ks.multiply(x));
  if (!m.indefinite && !(m.rayleigh < 1e-11))
    return m; // the softest mode deforms something: not a mechanism
  m.found = !m.indefinite;
  m.mode = x;
  double amax = 0;
  std::vector<double> amp(K.nodes(), 0.0);
  for (long p = 0; p < K.nodes(); ++p) {
    for (long k = K.node_ptr[p]; k < K.node_ptr[p + 1]; ++k)
      amp[p] = std::max(amp[p], std::abs(x[k]));
    amax = std::max(amax, amp[p]);
  }
  for (long p = 0; p < K.nodes(); ++p)
    if (amp[p] > 1e-3 * amax) m.nodes.push_back(p);
  return m;
}

} // namespace bdem
