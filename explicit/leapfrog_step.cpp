// The explicit solver's step: the wall springs at n, the particle pass (gather every
// interaction's forces on a block of particles, integrate them with Cundall's damping), then the
// bonds, contacts and segment walls from the state at n+1.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "explicit/ExplicitSolver.hpp"
#include "parallel/ThreadPartials.hpp"

namespace bdem {
namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
} // namespace

// NC: the components per particle, when known at compile time (0: nc_), so the loop over them
// unrolls.
template <int NC>
void ExplicitSolver::integrate(std::size_t p0, std::size_t p1, double* force, PassSums& sums) {
  const double dt = dt_, alpha = params_.damping, gravity = model_.gravity;
  const int nc = NC > 0 ? NC : nc_;
  const double* inv_m = inv_mass_.data();
  const double* uy = u_[cy_].data();
  double ke = sums.kinetic, fmax = sums.fmax, damped = sums.damped, height = sums.weight_height;
  for (std::size_t p = p0; p < p1; ++p) {
    double* f = force + static_cast<std::size_t>(nc) * (p - p0);
    if (gravity) {
      f[cy_] -= gravity / inv_m[p];
      height += uy[p] / inv_m[p]; // sum m uy(n): gravity's work so far
    }
    for (int c = 0; c < nc; ++c) {
      if (!((free_[p] >> c) & 1)) continue;
      if ((translations_ >> c) & 1) fmax = std::max(fmax, std::abs(f[c]));
      const double inv = inv_of_[c][p];
      double& v = v_[c][p];
      const double vold = v;
      // Cundall's local damping: a force share alpha*|f| always against the motion.
      const double drag = alpha * std::abs(f[c]) * (vold > 0 ? 1.0 : vold < 0 ? -1.0 : 0.0);
      const double vnew = vold + dt * (f[c] - drag) * inv;
      ke += 0.5 * vold * vnew / inv;
      damped += drag * 0.5 * (vold + vnew) * dt; // the damping force's work, at mid-step speed
      v = vnew;
      u_[c][p] += dt * vnew;
    }
  }
  sums = {ke, fmax, damped, height};
}

void ExplicitSolver::step() {
  const double dt = dt_;
  // The wall springs' forces at n: from u(n) and the walls where this step ends.
  const double wall_energy_n = walls_.update(motion_state(time_), dt);
  const int threads = omp_get_max_threads();
  ThreadPartials part(threads);
  const auto t0 = Clock::now();
  // Waking threads costs more than small models' whole step.
#pragma omp parallel if (n_ > 4096)
  {
    const int t = omp_get_thread_num();
    const StaticShare share(n_, t, omp_get_num_threads());
    PassSums sums;
    // The forces on a block of particles, gathered from each interaction in turn.
    constexpr std::size_t block = 256;
    double force[6 * block];
    const std::size_t nc = static_cast<std::size_t>(nc_);
    for (std::size_t p0 = share.begin; p0 < share.end; p0 += block) {
      const std::size_t p1 = std::min(p0 + block, share.end);
      std::fill(force, force + nc * (p1 - p0), 0.0);
      for (const DynamicInteraction* a : gathered_)
        a->gather(p0, p1, force);
      if (nc_ == 3)
        integrate<3>(p0, p1, force, sums);
      else if (nc_ == 2)
        integrate<2>(p0, p1, force, sums);
      else
        integrate<0>(p0, p1, force, sums);
    }
    part.sum[t] = sums.kinetic;
    part.sum2[t] = sums.damped;
    part.sum3[t] = sums.weight_height;
    part.max[t] = sums.fmax;
  }
  kinetic_ = part.total();
  damping_work_ += part.total2();
  if (const double gravity = model_.gravity) {
    if (steps_ == 0) mass_uy_start_ = part.total3();
    gravity_work_ = gravity * (mass_uy_start_ - part.total3()); // exact: the weight is constant
  }
  const double fmax = part.maximum();
  const auto t1 = Clock::now();
  const double bonds = bonds_->update(motion_state(time_ + dt), dt);
  timings_.particles += std::chrono::duration<double>(t1 - t0).count();
  timings_.bonds += seconds_since(t1);
  const auto [contacts, segments] = contact_updates();
  potential_ = wall_energy_n + bonds + contacts + segments;
  if (steps_ == 0) initial_elastic_ = potential_;
  const double mean = bonds_->mean_force();
  unbalanced_ = mean > 0 ? fmax / mean : (fmax > 0 ? INFINITY : 0.0);
  time_ += dt;
  ++steps_;
}

void ExplicitSolver::advance_kinematically(const std::vector<double>& u_next,
                                           const std::vector<double>& v_half) {
  const auto nc = static_cast<std::size_t>(nc_);
  if (u_next.size() != nc * n_ || v_half.size() != nc * n_)
    throw std::invalid_argument("advance_kinematically: expected full vectors");
  for (std::size_t k = 0; k < n_; ++k)
    for (std::size_t c = 0; c < nc; ++c) {
      u_[c][k] = u_next[nc * k + c];
      v_[c][k] = v_half[nc * k + c];
    }
  const double bonds = bonds_->update(motion_state(time_ + dt_), dt_);
  const auto [contacts, segments] = contact_updates();
  potential_ = bonds + contacts + segments;
  time_ += dt_;
  ++steps_;
}

// The time an update spends in its list's checks and rebuilds counts as detection, the rest as
// the contacts' force pass.
template <class I>
double ExplicitSolver::timed_update(I& interaction) {
  const double before = interaction.detection_seconds();
  const auto t0 = Clock::now();
  const double e = interaction.update(motion_state(time_ + dt_), dt_);
  const double detecting = interaction.detection_seconds() - before;
  timings_.detection += detecting;
  timings_.contacts += seconds_since(t0) - detecting;
  return e;
}

std::pair<double, double> ExplicitSolver::contact_updates() {
  // After the bonds' update: the contacts take the pairs of bonds broken in it.
  const double contacts = contacts_ ? timed_update(*contacts_) : 0.0;
  const double segments = segments_ ? timed_update(*segments_) : 0.0;
  return {contacts, segments};
}

} // namespace bdem
