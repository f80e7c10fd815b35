#include "explicit/ExplicitSolver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <omp.h>
#include <sstream>

#include "assembly/assemble_stiffness.hpp"
#include "interactions/bonded_disk_dynamics.hpp"
#include "parallel/ThreadPartials.hpp"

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

// A checkpoint's time is its step count times dt, summed step by step: the rounding of n
// additions is below n^2 eps dt, so for any run of fewer than ~10^7 steps a count off by one step
// is told apart from it.
void check_time(double time, long steps, double dt) {
  const double n = static_cast<double>(steps);
  const double slack = dt * (1e-9 + n * n * std::numeric_limits<double>::epsilon());
  if (!(std::abs(time - n * dt) <= slack)) {
    std::ostringstream m;
    m.precision(17);
    m << "'run/steps' is " << steps << " and 'run/dt' " << dt << ", so 'run/time' must be "
      << n * dt << ", but it is " << time;
    throw CheckpointError(m.str());
  }
}

} // namespace

ExplicitSolver::ExplicitSolver(const Model& model, const DofMap& free, const ExplicitParams& p)
    : model_(model), params_(p), n_(model.particles.size()),
      bonds_(std::make_unique<BondedDiskDynamics>(model)),
      walls_(model.walls, model.wall_contacts, n_, DofLayout::disk2d()) {
  if (!(p.damping >= 0 && p.damping < 1))
    throw std::invalid_argument("explicit.damping must lie in [0, 1)");
  if (!(p.safety > 0 && p.safety <= 1))
    throw std::invalid_argument("explicit.safety must lie in (0, 1]");
  const Particles& P = model.particles;
  x0_ = P.x;
  y0_ = P.y;
  for (auto* v : {&ux_, &uy_, &th_, &vx_, &vy_, &w_})
    v->assign(n_, 0.0);
  inv_m_.resize(n_);
  inv_i_.resize(n_);
  free_.resize(n_);
  for (std::size_t k = 0; k < n_; ++k) {
    inv_m_[k] = 1 / P.mass[k];
    inv_i_[k] = 1 / P.inertia[k];
    free_[k] = static_cast<std::uint8_t>(free.active(k, 0) | free.active(k, 1) << 1 |
                                         free.active(k, 2) << 2);
  }
  radius_ = P.radius;
  // Stability limit from the assembled stiffness of the same unknowns.
  StiffnessAssembler a(model, free);
  a.assemble();
  std::vector<double> mass(free.size());
  for (std::size_t k = 0; k < n_; ++k)
    for (int c = 0; c < 3; ++c)
      if (free.active(k, c)) mass[free.index(k, c)] = c < 2 ? P.mass[k] : P.inertia[k];
  // Contacts add stiffness where disks touch: the pairs within reach now, each with the contact
  // springs (a lever of its radius on each disk), enter the bound as well.
  std::vector<double> extra(free.size(), 0.0);
  double rmean = 0;
  for (double r : P.radius)
    rmean += r / static_cast<double>(std::max<std::size_t>(1, n_));
  const double skin = p.skin > 0 ? p.skin : 0.5 * rmean;
  if (!model.segments.empty()) {
    segments_.emplace(model.segments, skin, n_);
    segments_->rebuild(motion_state(0.0), 0.0);
    // Any disk may come to touch every wall: each wall's contact stiffness on each disk.
    for (std::size_t k = 0; k < n_; ++k)
      for (const SegmentWall& w : model.segments) {
        const double R = P.radius[k];
        const double rows[3] = {std::sqrt(2.0) * (w.kn + w.ks) + w.ks * R,
                                std::sqrt(2.0) * (w.kn + w.ks) + w.ks * R,
                                w.ks * R * (std::sqrt(2.0) + R)};
        for (int comp = 0; comp < 3; ++comp)
          if (free.active(k, comp)) extra[free.index(k, comp)] += rows[comp];
      }
  }
  if (p.contacts) {
    contacts_.emplace(*p.contacts, skin, n_, *bonds_);
    contacts_->rebuild(motion_state(0.0));
    BondLawParams cp;
    cp.kn = p.contacts->kn;
    cp.ks = p.contacts->ks;
    const BondLaw contact_law(cp);
    for (const auto& c : contacts_->all_pairs()) {
      const double dx = P.x[c.second] - P.x[c.first], dy = P.y[c.second] - P.y[c.first];
      const double l = std::sqrt(dx * dx + dy * dy);
      if (!(l > 0)) continue;
      const BondFrame f{dx / l, dy / l, P.radius[c.first], P.radius[c.second], 0.0};
      const Matrix6 Kc = contact_law.stiffness(f);
      const int end[2] = {c.first, c.second};
      for (int r = 0; r < 6; ++r) {
        const int k = end[r / 3], comp = r % 3;
        if (!free.active(k, comp)) continue;
        double sum = 0;
        for (int q = 0; q < 6; ++q)
          sum += std::abs(Kc(r, q));
        extra[free.index(k, comp)] += sum;
      }
    }
    // A disk alone now may meet another later: each is bounded as touching at least one of its
    // own size, along the diagonal (where |nx| + |ny| is largest).
    for (std::size_t k = 0; k < n_; ++k) {
      const double h = std::sqrt(0.5);
      const Matrix6 Kc = contact_law.stiffness(BondFrame{h, h, P.radius[k], P.radius[k], 0.0});
      for (int comp = 0; comp < 3; ++comp) {
        if (!free.active(k, comp)) continue;
        double sum = 0;
        for (int q = 0; q < 6; ++q)
          sum += std::abs(Kc(comp, q));
        extra[free.index(k, comp)] = std::max(extra[free.index(k, comp)], sum);
      }
    }
  }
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
  // The particle pass gathers the forces in this order (the walls' first).
  if (!walls_.empty()) gathered_.push_back(&walls_);
  gathered_.push_back(bonds_.get());
  if (contacts_) gathered_.push_back(&*contacts_);
  if (segments_) gathered_.push_back(&*segments_);
}

void ExplicitSolver::start_from(const std::vector<double>& u, const std::vector<BondForce>& F) {
  if (steps_ != 0) throw std::logic_error("start_from: the run has begun");
  if (u.size() != 3 * n_)
    throw std::invalid_argument("start_from: expected 3n displacements and a force per bond");
  for (std::size_t k = 0; k < n_; ++k) {
    ux_[k] = u[3 * k], uy_[k] = u[3 * k + 1], th_[k] = u[3 * k + 2];
    vx_[k] = vy_[k] = w_[k] = 0;
  }
  bonds_->start_from(motion_state(0.0), F);
  // The segment walls press as the overlaps at u say, without shear (the static walls had
  // none).
  if (segments_) segments_->start_from(motion_state(0.0));
  if (contacts_) contacts_->invalidate();
}

void ExplicitSolver::set_wall_displacement(std::size_t wall, double ux, double uy) {
  // Before the first step this places the wall (the start state), it does not move it.
  walls_.set_displacement(wall, ux, uy, steps_ == 0);
}

void ExplicitSolver::step() {
  const double dt = dt_, alpha = params_.damping, gravity = model_.gravity;
  // The wall springs' forces at n: from u(n) and the walls where this step ends.
  const double wall_energy_n = walls_.update(motion_state(time_), dt);
  const int threads = omp_get_max_threads();
  ThreadPartials part(threads);
  const auto t0 = std::chrono::steady_clock::now();
  // Waking threads costs more than small models' whole step.
#pragma omp parallel if (n_ > 4096)
  {
    const int t = omp_get_thread_num();
    const StaticShare share(n_, t, omp_get_num_threads());
    double ke = 0, fmax = 0, damped = 0, weight_height = 0;
    // The forces on a block of particles, gathered from each interaction in turn.
    constexpr std::size_t block = 256;
    double force[3 * block];
    for (std::size_t p0 = share.begin; p0 < share.end; p0 += block) {
      const std::size_t p1 = std::min(p0 + block, share.end);
      std::fill(force, force + 3 * (p1 - p0), 0.0);
      for (const DynamicInteraction* a : gathered_)
        a->gather(p0, p1, force);
      for (std::size_t p = p0; p < p1; ++p) {
        double* f = force + 3 * (p - p0);
        if (gravity) {
          f[1] -= gravity / inv_m_[p];
          weight_height += uy_[p] / inv_m_[p]; // sum m uy(n): gravity's work so far
        }
        double* v[3] = {&vx_[p], &vy_[p], &w_[p]};
        double* u[3] = {&ux_[p], &uy_[p], &th_[p]};
        const double inv[3] = {inv_m_[p], inv_m_[p], inv_i_[p]};
        for (int c = 0; c < 3; ++c) {
          if (!((free_[p] >> c) & 1)) continue;
          if (c < 2) fmax = std::max(fmax, std::abs(f[c]));
          const double vold = *v[c];
          // Cundall's local damping: a force share alpha*|f| always against the motion.
          const double drag = alpha * std::abs(f[c]) * (vold > 0 ? 1.0 : vold < 0 ? -1.0 : 0.0);
          const double vnew = vold + dt * (f[c] - drag) * inv[c];
          ke += 0.5 * vold * vnew / inv[c];
          damped += drag * 0.5 * (vold + vnew) * dt; // the damping force's work, at mid-step speed
          *v[c] = vnew;
          *u[c] += dt * vnew;
        }
      }
    }
    part.sum[t] = ke;
    part.sum2[t] = damped;
    part.sum3[t] = weight_height;
    part.max[t] = fmax;
  }
  kinetic_ = part.total();
  damping_work_ += part.total2();
  if (gravity) {
    if (steps_ == 0) mass_uy_start_ = part.total3();
    gravity_work_ = gravity * (mass_uy_start_ - part.total3()); // exact: the weight is constant
  }
  const double fmax = part.maximum();
  const auto t1 = std::chrono::steady_clock::now();
  const double bonds = bonds_->update(motion_state(time_ + dt), dt);
  const auto t2 = std::chrono::steady_clock::now();
  const double contacts = contact_update(), segments = segment_update();
  potential_ = wall_energy_n + bonds + contacts + segments;
  timings_.particles += std::chrono::duration<double>(t1 - t0).count();
  timings_.bonds += std::chrono::duration<double>(t2 - t1).count();
  if (steps_ == 0) initial_elastic_ = potential_;
  const double mean = bonds_->mean_force();
  unbalanced_ = mean > 0 ? fmax / mean : (fmax > 0 ? INFINITY : 0.0);
  time_ += dt;
  ++steps_;
}

void ExplicitSolver::advance_kinematically(const std::vector<double>& u_next,
                                           const std::vector<double>& v_half) {
  if (u_next.size() != 3 * n_ || v_half.size() != 3 * n_)
    throw std::invalid_argument("advance_kinematically: expected 3n values");
  for (std::size_t k = 0; k < n_; ++k) {
    ux_[k] = u_next[3 * k];
    uy_[k] = u_next[3 * k + 1];
    th_[k] = u_next[3 * k + 2];
    vx_[k] = v_half[3 * k];
    vy_[k] = v_half[3 * k + 1];
    w_[k] = v_half[3 * k + 2];
  }
  const double bonds = bonds_->update(motion_state(time_ + dt_), dt_);
  const double contacts = contact_update(), segments = segment_update();
  potential_ = bonds + contacts + segments;
  time_ += dt_;
  ++steps_;
}

// Contacts and segment walls from the state at the step's end; their list checks and rebuilds
// count as detection.
template <class I>
double ExplicitSolver::timed_update(I& interaction, double& detection) {
  const double before = interaction.detection_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  const double e = interaction.update(motion_state(time_ + dt_), dt_);
  const double spent = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double detecting = interaction.detection_seconds() - before;
  detection += detecting;
  timings_.contacts += spent - detecting;
  return e;
}

double ExplicitSolver::contact_update() {
  return contacts_ ? timed_update(*contacts_, timings_.detection) : 0.0;
}

double ExplicitSolver::segment_update() {
  return segments_ ? timed_update(*segments_, timings_.detection) : 0.0;
}

void ExplicitSolver::save(SavedState& out) const {
  out.put("disks/ux", ux_), out.put("disks/uy", uy_), out.put("disks/theta", th_);
  out.put("disks/vx", vx_), out.put("disks/vy", vy_), out.put("disks/omega", w_);
  bonds_->save(out);
  walls_.save(out);
  out.put("run/dt", dt_);
  out.put("run/time", time_);
  out.put_count("run/steps", steps_);
  // A checkpoint holds finite numbers only (io/Checkpoint refuses any other): the unbalanced
  // ratio is infinite while no bond carries force, so that travels as a flag.
  const bool unbounded = std::isinf(unbalanced_);
  out.put("run/energies",
          std::vector<double>{kinetic_, potential_, unbounded ? 0.0 : unbalanced_,
                              bonds_->mean_force(), bonds_->breakage_energy(), walls_.work(),
                              damping_work_, initial_elastic_, gravity_work_, mass_uy_start_});
  out.put_count("run/unbalanced_infinite", unbounded);
  if (contacts_) contacts_->save(out);
  if (segments_) segments_->save(out);
}

void ExplicitSolver::restore(const SavedState& in) {
  in.take("disks/ux", ux_, n_), in.take("disks/uy", uy_, n_), in.take("disks/theta", th_, n_);
  in.take("disks/vx", vx_, n_), in.take("disks/vy", vy_, n_), in.take("disks/omega", w_, n_);
  bonds_->restore(in);
  // After the arrays, whose lengths tell another model apart first.
  if (in.scalar("run/dt") != dt_)
    throw CheckpointError("'run/dt' differs from this run's time step (another model or other "
                          "explicit parameters)");
  walls_.restore(in);
  steps_ = static_cast<long>(in.count_in("run/steps", 0, std::numeric_limits<long>::max()));
  time_ = in.scalar("run/time");
  check_time(time_, steps_, dt_);
  std::vector<double> e;
  in.take("run/energies", e, 10);
  // e[3], e[4] and e[5] (the bonds' mean force and breakage energy, the walls' work) are the
  // interactions' to restore.
  kinetic_ = e[0], potential_ = e[1], unbalanced_ = e[2];
  damping_work_ = e[6], initial_elastic_ = e[7];
  gravity_work_ = e[8], mass_uy_start_ = e[9];
  if (in.count_in("run/unbalanced_infinite", 0, 1) != 0) unbalanced_ = INFINITY;
  if (contacts_) contacts_->restore(in);
  if (segments_) segments_->restore(in);
}

EnergyBalance ExplicitSolver::energy() const {
  EnergyBalance e;
  e.kinetic = kinetic_;
  e.elastic = potential_;
  e.initial = initial_elastic_;
  e.work = walls_.work() + (segments_ ? segments_->work() : 0.0);
  e.gravity = gravity_work_;
  e.damping = damping_work_;
  e.friction =
      (contacts_ ? contacts_->dissipated() : 0.0) + (segments_ ? segments_->dissipated() : 0.0);
  e.breakage = bonds_->breakage_energy();
  return e;
}

MotionState ExplicitSolver::motion_state(double time) const {
  MotionState s;
  s.n = n_;
  s.components = 3;
  s.x0[0] = x0_.data(), s.x0[1] = y0_.data();
  s.u[0] = ux_.data(), s.u[1] = uy_.data(), s.u[2] = th_.data();
  s.v[0] = vx_.data(), s.v[1] = vy_.data(), s.v[2] = w_.data();
  s.radius = radius_.data();
  s.step = steps_;
  s.time = time;
  return s;
}

namespace {
std::vector<double> interleave(const std::vector<double>& a, const std::vector<double>& b,
                               const std::vector<double>& c) {
  std::vector<double> out(3 * a.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    out[3 * k] = a[k];
    out[3 * k + 1] = b[k];
    out[3 * k + 2] = c[k];
  }
  return out;
}
} // namespace

std::vector<double> ExplicitSolver::displacement() const {
  return interleave(ux_, uy_, th_);
}
std::vector<double> ExplicitSolver::velocity() const {
  return interleave(vx_, vy_, w_);
}

std::vector<BondForce> ExplicitSolver::bond_forces() const {
  return bonds_->forces();
}

std::vector<WallReaction> ExplicitSolver::wall_reactions() const {
  return bdem::wall_reactions(walls_.walls(), model_.wall_contacts, displacement());
}

} // namespace bdem
