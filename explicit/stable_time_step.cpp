// The explicit solver's time step: the stability limit of the leapfrog, 2 / sqrt(lambda_max(M^-1
// K)), with lambda_max bounded by Gershgorin's theorem on the assembled stiffness of the
// unknowns (bonds and wall springs) plus the bounds the contacts and segment walls give of
// theirs, which come and go during the run. A law whose K is too costly to assemble (the DLSM:
// hundreds of non-zeros per row) bounds its rows' sums of |K| itself, bond by bond, in memory
// O(particles): an upper bound of Gershgorin's, so as safe.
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

// The same bound without an assembled K, from a law that bounds its bonds' rows
// (DynamicBonds::add_stiffness_bound): those rows plus the wall springs' (kn n n^T on the first
// two translations of each contact) plus `extra`, over the free components' inertia.
double row_bound(const Model& m, const std::vector<std::uint8_t>& free, const DofLayout& L,
                 std::vector<double> rows, const std::vector<double>& extra) {
  const auto nc = static_cast<std::size_t>(L.components);
  const int cx = L.translation(0), cy = L.translation(1);
  const auto is_free = [&](std::size_t k, int c) { return (free[k] >> c & 1u) != 0; };
  for (const WallContact& wc : m.wall_contacts) {
    const Wall& w = m.walls[static_cast<std::size_t>(wc.wall)];
    const auto k = static_cast<std::size_t>(wc.particle);
    const double n[2] = {std::abs(w.nx), std::abs(w.ny)};
    const double s = (is_free(k, cx) ? n[0] : 0.0) + (is_free(k, cy) ? n[1] : 0.0);
    rows[nc * k + static_cast<std::size_t>(cx)] += w.kn * n[0] * s;
    rows[nc * k + static_cast<std::size_t>(cy)] += w.kn * n[1] * s;
  }
  double lam = 0;
  for (std::size_t k = 0; k < free.size(); ++k)
    for (std::size_t c = 0; c < nc; ++c)
      if (is_free(k, static_cast<int>(c))) {
        const double inertia =
            L.is_rotation(static_cast<int>(c)) ? m.particles.inertia[k] : m.particles.mass[k];
        lam = std::max(lam, (rows[nc * k + c] + extra[nc * k + c]) / inertia);
      }
  return lam;
}

} // namespace

double ExplicitSolver::stiffness_bound(const DofMap& free, std::vector<double> extra) const {
  const auto nc = static_cast<std::size_t>(nc_);
  std::vector<double> rows(nc * n_, 0.0);
  if (!params_.assembled_bound && bonds_->add_stiffness_bound(free_.data(), rows.data()))
    return row_bound(model_, free_, layout_, std::move(rows), extra);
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
  std::vector<double> by_unknown(free.size(), 0.0);
  for (std::size_t k = 0; k < n_; ++k)
    for (int c = 0; c < nc_; ++c)
      if (free.active(k, c)) by_unknown[free.index(k, c)] = extra[nc * k + c];
  return gershgorin_bound(a.matrix(), mass, by_unknown);
}

void ExplicitSolver::choose_time_step(const DofMap& free) {
  const ExplicitParams& p = params_;
  // The contacts' and segment walls' row bounds, per particle and component.
  const auto nc = static_cast<std::size_t>(nc_);
  std::vector<double> rows(nc * n_, 0.0);
  const MotionState now = motion_state(0.0);
  if (segments_) segments_->add_stiffness_bound(now, rows.data());
  if (contacts_) contacts_->add_stiffness_bound(now, rows.data());
  const double lam = stiffness_bound(free, std::move(rows));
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
