// The explicit solver's time step: the stability limit of the leapfrog, 2 / sqrt(lambda_max(M^-1
// K)), with lambda_max bounded by Gershgorin's theorem on the assembled stiffness of the
// unknowns (bonds and wall springs) plus the bounds the contacts and segment walls give of
// theirs, which come and go during the run.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "assembly/assemble_stiffness.hpp"
#include "explicit/ExplicitSolver.hpp"

namespace bdem {
namespace {

// Gershgorin's bound on lambda_max(M^-1 K): max over rows of (sum |K_rc| + extra_r) / M_r.
double gershgorin_bound(const SymmetricMatrix& K, const std::vector<double>& mass_of_unknown,
                        std::vector<double> row) {
  row.resize(K.n, 0.0);
  for (long c = 0; c < K.n; ++c)
    for (long k = K.colptr[c]; k < K.colptr[c + 1]; ++k) {
      const double a = std::abs(K.values[k]);
      row[K.rowind[k]] += a;
      if (K.rowind[k] != c) row[c] += a;
    }
  double lam = 0;
  for (long r = 0; r < K.n; ++r)
    lam = std::max(lam, row[r] / mass_of_unknown[r]);
  return lam;
}

} // namespace

void ExplicitSolver::choose_time_step(const DofMap& free) {
  const ExplicitParams& p = params_;
  const Particles& P = model_.particles;
  StiffnessAssembler a(model_, free);
  a.assemble();
  // The inertia of each unknown by its kind: a translation's is the mass, a rotation's the
  // moment of inertia.
  std::vector<double> mass(free.size());
  for (std::size_t k = 0; k < n_; ++k)
    for (int c = 0; c < nc_; ++c)
      if (free.active(k, c))
        mass[free.index(k, c)] = layout_.is_rotation(c) ? P.inertia[k] : P.mass[k];
  // The contacts' and segment walls' row bounds, per particle and component.
  const auto nc = static_cast<std::size_t>(nc_);
  std::vector<double> rows(nc * n_, 0.0);
  const MotionState now = motion_state(0.0);
  if (segments_) segments_->add_stiffness_bound(now, rows.data());
  if (contacts_) contacts_->add_stiffness_bound(now, rows.data());
  std::vector<double> extra(free.size(), 0.0);
  for (std::size_t k = 0; k < n_; ++k)
    for (int c = 0; c < nc_; ++c)
      if (free.active(k, c)) extra[free.index(k, c)] = rows[nc * k + c];
  const double lam = gershgorin_bound(a.matrix(), mass, extra);
  dt_crit_ = lam > 0 ? 2 / std::sqrt(lam) : INFINITY;
  if (p.dt) {
    if (!(*p.dt > 0) || !std::isfinite(*p.dt))
      throw UnstableTimeStep("explicit.dt must be a positive finite number");
    if (*p.dt > dt_crit_) {
      std::ostringstream s;
      s << "explicit.dt = " << *p.dt << " s is above the stability limit " << dt_crit_
        << " s of this model (2/sqrt(lambda_max(M^-1 K)), Gershgorin bound); use at most that, "
           "or leave explicit.dt out to take explicit.safety times it";
      throw UnstableTimeStep(s.str());
    }
    dt_ = *p.dt;
  } else {
    if (!std::isfinite(dt_crit_))
      throw UnstableTimeStep("the model has no stiffness: no time step");
    dt_ = p.safety * dt_crit_;
  }
}

} // namespace bdem
