#include "statics/instability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "assembly/assemble_stiffness.hpp"

namespace bdem {

ModePlaces mode_places(const Model& m, const SymmetricMatrix& K, const std::vector<double>& mode) {
  return mode_places(m, K.node_ptr, mode);
}

ModePlaces mode_places(const Model& m, const std::vector<long>& node_ptr,
                       const std::vector<double>& mode) {
  const Particles& P = m.particles;
  const bool three = P.is_3d();
  const std::vector<double>* axes[3] = {&P.x, &P.y, three ? &P.z : nullptr};
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  double rmean = 0;
  for (std::size_t p = 0; p < P.size(); ++p) {
    for (int a = 0; a < (three ? 3 : 2); ++a)
      lo[a] = std::min(lo[a], (*axes[a])[p]), hi[a] = std::max(hi[a], (*axes[a])[p]);
    rmean += P.radius[p] / static_cast<double>(P.size());
  }
  ModePlaces w;
  double total = 0, most = -1;
  const long nodes = static_cast<long>(node_ptr.size()) - 1;
  for (long p = 0; p < nodes && p < static_cast<long>(P.size()); ++p) {
    double a2 = 0;
    for (long k = node_ptr[p]; k < node_ptr[p + 1]; ++k)
      a2 += mode[k] * mode[k];
    int sides = 0;
    for (int a = 0; a < (three ? 3 : 2); ++a) {
      const double v = (*axes[a])[p];
      sides += (v - lo[a] < rmean) || (hi[a] - v < rmean);
    }
    (sides == 0 ? w.interior : sides == 1 ? w.faces : sides == 2 ? w.edges : w.corners) += a2;
    total += a2;
    if (a2 > most) most = a2, w.largest = p;
  }
  if (total > 0)
    for (double* s : {&w.interior, &w.faces, &w.edges, &w.corners})
      *s /= total;
  return w;
}

double stability_limit(const Model& m, const DofMap& dofs, LinearSolver& solver) {
  Model trial = m;
  const auto definite = [&](double r) {
    trial.law.ks = r * m.law.kn;
    StiffnessAssembler a(trial, dofs);
    a.assemble();
    try {
      solver.factor(a.matrix());
      return true;
    } catch (const SingularSystem&) {
      return false;
    }
  };
  double fails = m.law.ks / m.law.kn, works = 0;
  if (!(fails < 0) || definite(fails) || !definite(works)) return NAN;
  while (works - fails > 1e-4)
    (definite(0.5 * (works + fails)) ? works : fails) = 0.5 * (works + fails);
  return works;
}

std::string instability_text(const Model& m, const ModePlaces& w, double limit) {
  const bool three = m.particles.is_3d();
  char buf[512];
  std::string s = "the stiffness matrix is not positive definite: the model is unstable, a mode "
                  "of negative energy lives ";
  if (three)
    std::snprintf(buf, sizeof buf,
                  "on the faces %.0f%%, edges %.0f%%, corners %.0f%%, interior %.0f%% (of its "
                  "squared amplitude)",
                  100 * w.faces, 100 * w.edges, 100 * w.corners, 100 * w.interior);
  else
    std::snprintf(buf, sizeof buf, "on the sides %.0f%%, corners %.0f%%, interior %.0f%%",
                  100 * w.faces, 100 * w.edges, 100 * w.interior);
  s += buf;
  if (w.largest >= 0) {
    const auto p = static_cast<std::size_t>(w.largest);
    if (three)
      std::snprintf(buf, sizeof buf, "; it moves particle %ld at (%g, %g, %g) most", w.largest,
                    m.particles.x[p], m.particles.y[p], m.particles.z[p]);
    else
      std::snprintf(buf, sizeof buf, "; it moves particle %ld at (%g, %g) most", w.largest,
                    m.particles.x[p], m.particles.y[p]);
    s += buf;
  }
  if (m.law.ks < 0 && m.law.kn > 0) {
    if (std::isfinite(limit))
      std::snprintf(buf, sizeof buf,
                    ". This model is stable for ks/kn above %.4f (bonds.ks_ratio; it has %.4f)",
                    limit, m.law.ks / m.law.kn);
    else
      std::snprintf(buf, sizeof buf,
                    ". Its shear stiffness is negative (ks/kn = %.4f, bonds.ks_ratio): raise it",
                    m.law.ks / m.law.kn);
    s += buf;
  }
  return s;
}

std::string describe_instability(const Model& m, const DofMap& dofs, const SymmetricMatrix& K,
                                 const Mechanism& mech, LinearSolver& solver) {
  // A bisection reassembles K a dozen times: for the models whose K fits a direct solver.
  const bool bisect = m.law.ks < 0 && m.law.kn > 0 && dofs.size() <= 300000;
  return instability_text(m, mode_places(m, K, mech.mode),
                          bisect ? stability_limit(m, dofs, solver) : NAN);
}

} // namespace bdem
