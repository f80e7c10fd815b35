#include "statics/matrix_free_instability.hpp"

#include <cmath>
#include <random>

#include "assembly/MatrixFreeStiffness.hpp"
#include "linalg/lowest_eigenpair.hpp"
#include "statics/instability.hpp"

namespace bdem {
namespace {

// LOBPCG's residual tolerance, in kn: the eigenvalue's error is about its square over the gap to
// the next one, far below the Newton step's 1e-4 kn.
constexpr double kResidual = 1e-6;
constexpr double kSettled = 1e-7; // kn: the value's accuracy where the vector does not settle
constexpr int kFirstIterations = 150, kStepIterations = 100, kNewtonSteps = 12;
constexpr double kLimitTolerance = 1e-4; // in ks/kn, as the assembled bisection's
constexpr int kBlock = 8; // vectors, where one does not settle: more than a surface cluster holds

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    s += a[i] * b[i];
  return s;
}

double quadratic_form(const LinearOperator& K, const std::vector<double>& v) {
  std::vector<double> Kv(v.size());
  K.apply(v.data(), Kv.data());
  return dot(v, Kv);
}

} // namespace

MatrixFreeInstability find_matrix_free_instability(const Model& m, const DofMap& dofs,
                                                   LinearSolver& solver) {
  MatrixFreeInstability out;
  const double kn = m.law.kn;
  out.scale = kn;
  const Preconditioner T = [&solver](const std::vector<double>& r) {
    return solver.precondition(r);
  };
  // A start with a share of every mode, the same on every run.
  std::mt19937_64 random(20261220);
  std::uniform_real_distribution<double> uniform(-1, 1);
  std::vector<double> start(static_cast<std::size_t>(dofs.size()));
  for (double& e : start)
    e = uniform(random);
  const MatrixFreeStiffness K(m, dofs);
  LowestEigenpair e =
      lowest_eigenpair(K, T, start, kResidual * kn, kSettled * kn, kFirstIterations);
  // On blocks larger than a few thousand particles the surface's unstable modes come in clusters
  // of close eigenvalues, among which one vector converges slowly (12 x 14 x 6 at -0.6: the
  // value falls 2e-4 kn every 20 iterations after 400). A block of vectors that holds the
  // cluster converges at the rate of the gap above it: it starts from the one vector's answer
  // and goes on for the Newton steps too.
  std::vector<std::vector<double>> block;
  if (!(e.converged || e.settled)) {
    block.push_back(e.vector);
    for (int j = 1; j < kBlock; ++j) {
      for (double& x : start)
        x = uniform(random);
      block.push_back(start);
    }
    const int before = e.iterations;
    e = lowest_eigenpair_block(K, T, std::move(block), kResidual * kn, kSettled * kn,
                               kFirstIterations, &block);
    e.iterations += before;
  }
  out.lowest = e.value;
  out.converged = e.converged || e.settled;
  out.iterations = e.iterations;
  out.mode = e.vector;
  // A vector of negative energy proves K indefinite (an unstable mode, not a mechanism) however
  // far it is from the lowest eigenvector; the limit needs the eigenvalue itself.
  if (!(m.law.ks < 0 && kn > 0 && out.converged && e.value < 0)) return out;

  // Newton on lambda_min(r) = 0 from r = ks/kn upwards. K(r) = K(0) + r kn K_s, so with the
  // lowest mode v of K(r), lambda'(r) = kn v^T K_s v = (lambda(r) - v^T K(0) v) / r. A concave
  // lambda_min keeps every step below the root: each r is still unstable, and the steps shrink
  // quadratically.
  Model trial = m;
  trial.law.ks = 0;
  const MatrixFreeStiffness K0(trial, dofs);
  double r = m.law.ks / kn, lambda = e.value;
  std::vector<double> v = e.vector;
  for (int step = 0; step < kNewtonSteps; ++step) {
    const double slope = (lambda - quadratic_form(K0, v)) / r;
    if (!(slope > 0)) return out;
    const double next = r - lambda / slope;
    if (!(next < 0)) return out; // K(0) not definite either: no limit below it
    trial.law.ks = next * kn;
    const MatrixFreeStiffness Kr(trial, dofs);
    LowestEigenpair f =
        block.empty() ? lowest_eigenpair(Kr, T, v, kResidual * kn, kSettled * kn, kStepIterations)
                      : lowest_eigenpair_block(Kr, T, block, kResidual * kn, kSettled * kn,
                                               kStepIterations, &block);
    out.iterations += f.iterations;
    if (!(f.converged || f.settled)) return out;
    const bool done = std::abs(next - r) < kLimitTolerance;
    r = next, lambda = f.value, v = std::move(f.vector);
    if (done) {
      out.limit = r;
      break;
    }
  }
  return out;
}

std::string describe_matrix_free_instability(const Model& m, const DofMap& dofs,
                                             const MatrixFreeInstability& found) {
  std::string s = instability_text(m, mode_places(m, dofs.node_ptr(), found.mode), found.limit);
  if (!found.converged)
    s += " (the mode shown has negative energy but is not yet the lowest eigenvector, so no "
         "ks/kn limit is given; solver.type = \"cholmod\" bisects for it where K fits)";
  return s;
}

} // namespace bdem
