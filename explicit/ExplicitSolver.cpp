// The explicit solver's construction (the state of the model's layout, the interactions), its
// start, and what it tells of its state. The step is in leapfrog_step.cpp, the time step in
// stable_time_step.cpp, the checkpoint state in checkpoint_state.cpp.
#include "explicit/ExplicitSolver.hpp"

#include <algorithm>
#include <stdexcept>

#include "interactions/law_registry.hpp"
#include "interactions/wall_spring.hpp"

namespace bdem {

ExplicitSolver::ExplicitSolver(const Model& model, const DofMap& free, const ExplicitParams& p)
    : model_(model), params_(p), layout_(model.layout), n_(model.particles.size()),
      nc_(layout_.components), bonds_(model_bond_dynamics(model)),
      walls_(model.walls, model.wall_contacts, n_, layout_) {
  if (!(p.damping >= 0 && p.damping < 1))
    throw std::invalid_argument("explicit.damping must lie in [0, 1)");
  if (!(p.safety > 0 && p.safety <= 1))
    throw std::invalid_argument("explicit.safety must lie in (0, 1]");
  if (!free.layout().same_as(layout_))
    throw std::invalid_argument("explicit solver: the unknowns are of another layout than the "
                                "model's");
  // Contacts and segment walls push and rub disks: they need the disks' rotations.
  if ((p.contacts || !model.segments.empty()) && !layout_.same_as(DofLayout::disk2d()))
    throw std::invalid_argument(
        "contacts and segment walls act on disks (ux, uy, theta); bonds.law = \"" + model.law.name +
        "\" has particles without rotations");
  const Particles& P = model.particles;
  x0_[0] = P.x;
  x0_[1] = P.y;
  if (P.is_3d()) x0_[2] = P.z;
  for (int c = 0; c < nc_; ++c) {
    u_[c].assign(n_, 0.0);
    v_[c].assign(n_, 0.0);
  }
  radius_ = P.radius;
  inv_mass_.resize(n_);
  if (layout_.count(DofKind::rotation) > 0) inv_inertia_.resize(n_);
  free_.resize(n_);
  for (std::size_t k = 0; k < n_; ++k) {
    inv_mass_[k] = 1 / P.mass[k];
    if (!inv_inertia_.empty()) inv_inertia_[k] = 1 / P.inertia[k];
    std::uint8_t bits = 0;
    for (int c = 0; c < nc_; ++c)
      bits = static_cast<std::uint8_t>(bits | free.active(k, c) << c);
    free_[k] = bits;
  }
  for (int c = 0; c < nc_; ++c) {
    inv_of_[c] = layout_.is_rotation(c) ? inv_inertia_.data() : inv_mass_.data();
    if (!layout_.is_rotation(c)) translations_ = static_cast<std::uint8_t>(translations_ | 1u << c);
    if (!layout_.is_rotation(c) && layout_.axis[c] == 1) cy_ = c;
  }
  double rmean = 0;
  for (double r : P.radius)
    rmean += r / static_cast<double>(std::max<std::size_t>(1, n_));
  const double skin = p.skin > 0 ? p.skin : 0.5 * rmean;
  if (!model.segments.empty()) {
    segments_.emplace(model.segments, skin, n_);
    segments_->rebuild(motion_state(0.0), 0.0);
  }
  if (p.contacts) {
    contacts_.emplace(*p.contacts, skin, n_, *bonds_);
    contacts_->rebuild(motion_state(0.0));
  }
  choose_time_step(free);
  // The particle pass gathers the forces in this order (the walls' first).
  if (!walls_.empty()) gathered_.push_back(&walls_);
  gathered_.push_back(bonds_.get());
  if (contacts_) gathered_.push_back(&*contacts_);
  if (segments_) gathered_.push_back(&*segments_);
}

void ExplicitSolver::start_from(const std::vector<double>& u, const std::vector<BondForce>& F) {
  if (steps_ != 0) throw std::logic_error("start_from: the run has begun");
  const auto nc = static_cast<std::size_t>(nc_);
  if (u.size() != nc * n_)
    throw std::invalid_argument("start_from: expected a full vector of displacements");
  for (std::size_t k = 0; k < n_; ++k)
    for (std::size_t c = 0; c < nc; ++c) {
      u_[c][k] = u[nc * k + c];
      v_[c][k] = 0;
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

MotionState ExplicitSolver::motion_state(double time) const {
  MotionState s;
  s.n = n_;
  s.components = nc_;
  for (int a = 0; a < layout_.dim; ++a)
    s.x0[a] = x0_[a].data();
  for (int c = 0; c < nc_; ++c) {
    s.u[c] = u_[c].data();
    s.v[c] = v_[c].data();
  }
  s.radius = radius_.data();
  s.step = steps_;
  s.time = time;
  return s;
}

namespace {
// Particle after particle, the layout's components of each.
std::vector<double> full_vector(const std::array<std::vector<double>, 6>& by_component, int nc,
                                std::size_t n) {
  std::vector<double> out(static_cast<std::size_t>(nc) * n);
  for (std::size_t k = 0; k < n; ++k)
    for (int c = 0; c < nc; ++c)
      out[static_cast<std::size_t>(nc) * k + c] = by_component[c][k];
  return out;
}
} // namespace

std::vector<double> ExplicitSolver::displacement() const {
  return full_vector(u_, nc_, n_);
}
std::vector<double> ExplicitSolver::velocity() const {
  return full_vector(v_, nc_, n_);
}

std::vector<BondForce> ExplicitSolver::bond_forces() const {
  return bonds_->forces();
}

std::vector<WallReaction> ExplicitSolver::wall_reactions() const {
  return bdem::wall_reactions(walls_.walls(), model_.wall_contacts, displacement(), layout_);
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

} // namespace bdem
