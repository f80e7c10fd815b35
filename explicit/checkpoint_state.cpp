// The explicit solver's whole state as named arrays (model/SavedState), for a checkpoint: the
// particles' displacements and velocities by component, each interaction's own arrays, and the
// run's clock and energy books.
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "explicit/ExplicitSolver.hpp"

namespace bdem {
namespace {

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

// The arrays of component c: its displacement by the layout's name ("disks/ux", "disks/theta";
// the disks' names, which checkpoints have always had, for every layout) and its velocity
// ("disks/vx", "disks/omega").
std::string displacement_key(const DofLayout& L, int c) {
  return std::string("disks/") + L.name[static_cast<std::size_t>(c)];
}
std::string velocity_key(const DofLayout& L, int c) {
  const char axis = "xyz"[L.axis[static_cast<std::size_t>(c)]];
  if (!L.is_rotation(c)) return std::string("disks/v") + axis;
  return L.count(DofKind::rotation) == 1 ? std::string("disks/omega")
                                         : std::string("disks/omega_") + axis;
}

} // namespace

void ExplicitSolver::save(SavedState& out) const {
  for (int c = 0; c < nc_; ++c) {
    out.put(displacement_key(layout_, c), u_[c]);
    out.put(velocity_key(layout_, c), v_[c]);
  }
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
  // The displacements first, then the velocities: a checkpoint of another model fails on the
  // first displacement's length.
  for (int c = 0; c < nc_; ++c)
    in.take(displacement_key(layout_, c), u_[c], n_);
  for (int c = 0; c < nc_; ++c)
    in.take(velocity_key(layout_, c), v_[c], n_);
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

} // namespace bdem
