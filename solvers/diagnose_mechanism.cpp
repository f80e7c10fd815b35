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
  solver.factor(Ks, 1e-10);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<double> x(K.n);
  for (auto& v : x)
    v = U(rng);
  for (int it = 0; it < 3; ++it) { // each pass multiplies the separation by lambda_min / sigma
    x = solver.solve(x);
    const double nx = std::sqrt(dot(x, x));
    for (auto& v : x)
      v /= nx;
  }
  m.rayleigh = dot(x, Ks.multiply(x));
  if (!(m.rayleigh < 1e-11)) return m; // the softest mode deforms something: not a mechanism
  m.found = true;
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
