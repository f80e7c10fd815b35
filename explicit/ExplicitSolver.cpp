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
    : model_(model), params_(p), walls_(model.walls), n_(model.particles.size()),
      bonds_(std::make_unique<BondedDiskDynamics>(model)) {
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
  for (const auto& c : model.wall_contacts) {
    wall_particle_.push_back(c.particle);
    wall_id_.push_back(c.wall);
  }
  if (!wall_particle_.empty()) {
    ext_x_.assign(n_, 0.0);
    ext_y_.assign(n_, 0.0);
  }
  for (const Wall& w : walls_)
    wall_prev_.emplace_back(w.ux, w.uy);
  wall_comp_prev_.assign(wall_particle_.size(), 0.0);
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
    segments_.emplace(model.segments, skin);
    segments_->rebuild(disk_state(), 0.0);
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
    contacts_.emplace(*p.contacts, skin);
    const DiskState st = disk_state();
    contacts_->rebuild(st, [this](int i, int j) { return bonds_->joins(i, j); });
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
}

void ExplicitSolver::start_from(const std::vector<double>& u, const std::vector<BondForce>& F) {
  if (steps_ != 0) throw std::logic_error("start_from: the run has begun");
  if (u.size() != 3 * n_)
    throw std::invalid_argument("start_from: expected 3n displacements and a force per bond");
  for (std::size_t k = 0; k < n_; ++k) {
    ux_[k] = u[3 * k], uy_[k] = u[3 * k + 1], th_[k] = u[3 * k + 2];
    vx_[k] = vy_[k] = w_[k] = 0;
  }
  bonds_->start_from(motion_state(), F);
  // The segment walls press as the overlaps at u say, without shear (the static walls had
  // none): a pass of no duration, which does no work and leaves no shear.
  if (segments_) {
    segments_->rebuild(disk_state(), 0.0);
    segments_->pass(disk_state(), 0.0, 0.0);
  }
  if (contacts_) contacts_->invalidate();
}

void ExplicitSolver::set_wall_displacement(std::size_t wall, double ux, double uy) {
  walls_.at(wall).ux = ux;
  walls_.at(wall).uy = uy;
  // Before the first step this places the wall (the start state), it does not move it.
  if (steps_ == 0) wall_prev_.at(wall) = {ux, uy};
}

void ExplicitSolver::step() {
  const double dt = dt_, alpha = params_.damping, gravity = model_.gravity;
  // Wall springs act on few particles: add them up first, serially.
  for (int p : wall_particle_)
    ext_x_[p] = ext_y_[p] = 0.0;
  double wall_energy_n = 0;
  for (std::size_t c = 0; c < wall_particle_.size(); ++c) {
    const Wall& w = walls_[wall_id_[c]];
    const int p = wall_particle_[c];
    const double comp = w.nx * (w.ux - ux_[p]) + w.ny * (w.uy - uy_[p]);
    ext_x_[p] += w.kn * comp * w.nx;
    ext_y_[p] += w.kn * comp * w.ny;
    wall_energy_n += 0.5 * w.kn * comp * comp;
    // The wall's work as the leapfrog's books have it: a wall moved by `move` since the last
    // step does kn move (comp(n) + comp(n-1)) / 2 on a spring, with the compressions this step
    // and the last one used (then work = change of kinetic + elastic energy exactly, for these
    // linear springs, undamped).
    const double move = w.nx * (w.ux - wall_prev_[wall_id_[c]].first) +
                        w.ny * (w.uy - wall_prev_[wall_id_[c]].second);
    if (steps_ == 0) wall_comp_prev_[c] = comp - move; // the start: placed, not yet moved
    wall_work_ += w.kn * move * 0.5 * (comp + wall_comp_prev_[c]);
    wall_comp_prev_[c] = comp;
  }
  for (std::size_t k = 0; k < walls_.size(); ++k)
    wall_prev_[k] = {walls_[k].ux, walls_[k].uy};
  const bool has_ext = !ext_x_.empty();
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
      for (std::size_t p = p0; p < p1; ++p) {
        double* f = force + 3 * (p - p0);
        f[0] = has_ext ? ext_x_[p] : 0.0, f[1] = has_ext ? ext_y_[p] : 0.0, f[2] = 0.0;
      }
      bonds_->gather(p0, p1, force);
      for (std::size_t p = p0; p < p1; ++p) {
        double* f = force + 3 * (p - p0);
        if (contacts_) contacts_->gather(p, f);
        if (segments_) segments_->gather(p, f);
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
  const double bonds = bond_update();
  const auto t2 = std::chrono::steady_clock::now();
  potential_ = wall_energy_n + bonds + contact_pass() + segment_pass();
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
  potential_ = bond_update() + contact_pass() + segment_pass();
  time_ += dt_;
  ++steps_;
}

double ExplicitSolver::bond_update() {
  const double e = bonds_->update(motion_state(), dt_);
  // The broken bonds' pairs are contact candidates now.
  if (bonds_->newly_broken() && contacts_) contacts_->invalidate();
  return e;
}

double ExplicitSolver::contact_pass() {
  if (!contacts_) return 0;
  const DiskState st = disk_state();
  const auto t0 = std::chrono::steady_clock::now();
  if (contacts_->stale(st))
    contacts_->rebuild(st, [this](int i, int j) { return bonds_->joins(i, j); });
  const auto t1 = std::chrono::steady_clock::now();
  const double e = contacts_->pass(st, dt_);
  timings_.detection += std::chrono::duration<double>(t1 - t0).count();
  timings_.contacts += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  return e;
}

void ExplicitSolver::save(SavedState& out) const {
  out.put("disks/ux", ux_), out.put("disks/uy", uy_), out.put("disks/theta", th_);
  out.put("disks/vx", vx_), out.put("disks/vy", vy_), out.put("disks/omega", w_);
  bonds_->save(out);
  std::vector<double> walls;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    walls.insert(walls.end(),
                 {walls_[w].ux, walls_[w].uy, wall_prev_[w].first, wall_prev_[w].second});
  out.put("walls/displacement", walls);
  out.put("walls/spring_compression", wall_comp_prev_);
  out.put("run/dt", dt_);
  out.put("run/time", time_);
  out.put_count("run/steps", steps_);
  // A checkpoint holds finite numbers only (io/Checkpoint refuses any other): the unbalanced
  // ratio is infinite while no bond carries force, so that travels as a flag.
  const bool unbounded = std::isinf(unbalanced_);
  out.put("run/energies",
          std::vector<double>{kinetic_, potential_, unbounded ? 0.0 : unbalanced_,
                              bonds_->mean_force(), bonds_->breakage_energy(), wall_work_,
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
  std::vector<double> walls;
  in.take("walls/displacement", walls, 4 * walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    walls_[w].ux = walls[4 * w], walls_[w].uy = walls[4 * w + 1];
    wall_prev_[w] = {walls[4 * w + 2], walls[4 * w + 3]};
  }
  in.take("walls/spring_compression", wall_comp_prev_, wall_particle_.size());
  steps_ = static_cast<long>(in.count_in("run/steps", 0, std::numeric_limits<long>::max()));
  time_ = in.scalar("run/time");
  check_time(time_, steps_, dt_);
  std::vector<double> e;
  in.take("run/energies", e, 10);
  // e[3] and e[4], the bonds' mean force and breakage energy, are the bonds' to restore.
  kinetic_ = e[0], potential_ = e[1], unbalanced_ = e[2];
  wall_work_ = e[5], damping_work_ = e[6], initial_elastic_ = e[7];
  gravity_work_ = e[8], mass_uy_start_ = e[9];
  if (in.count_in("run/unbalanced_infinite", 0, 1) != 0) unbalanced_ = INFINITY;
  if (contacts_) contacts_->restore(in, n_);
  if (segments_) segments_->restore(in, n_);
}

EnergyBalance ExplicitSolver::energy() const {
  EnergyBalance e;
  e.kinetic = kinetic_;
  e.elastic = potential_;
  e.initial = initial_elastic_;
  e.work = wall_work_ + (segments_ ? segments_->work() : 0.0);
  e.gravity = gravity_work_;
  e.damping = damping_work_;
  e.friction =
      (contacts_ ? contacts_->dissipated() : 0.0) + (segments_ ? segments_->dissipated() : 0.0);
  e.breakage = bonds_->breakage_energy();
  return e;
}

double ExplicitSolver::segment_pass() {
  if (!segments_) return 0;
  const DiskState st = disk_state();
  const double t = time_ + dt_; // the positions are those at the step's end
  const auto t0 = std::chrono::steady_clock::now();
  if (segments_->stale(st, t)) segments_->rebuild(st, t);
  const auto t1 = std::chrono::steady_clock::now();
  const double e = segments_->pass(st, dt_, t);
  timings_.detection += std::chrono::duration<double>(t1 - t0).count();
  timings_.contacts += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  return e;
}

MotionState ExplicitSolver::motion_state() const {
  MotionState s;
  s.n = n_;
  s.components = 3;
  s.x0[0] = x0_.data(), s.x0[1] = y0_.data();
  s.u[0] = ux_.data(), s.u[1] = uy_.data(), s.u[2] = th_.data();
  s.v[0] = vx_.data(), s.v[1] = vy_.data(), s.v[2] = w_.data();
  s.radius = radius_.data();
  s.step = steps_;
  s.time = time_ + dt_;
  return s;
}

DiskState ExplicitSolver::disk_state() const {
  return {x0_.data(), y0_.data(), ux_.data(), uy_.data(), radius_.data(),
          vx_.data(), vy_.data(), w_.data(),  n_};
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
  return bdem::wall_reactions(walls_, model_.wall_contacts, displacement());
}

} // namespace bdem
