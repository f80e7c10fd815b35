#include "interactions/wall_spring_dynamics.hpp"

#include <stdexcept>

#include "interactions/wall_spring.hpp"

namespace bdem {

WallSpringDynamics::WallSpringDynamics(std::vector<Wall> walls,
                                       const std::vector<WallContact>& contacts, std::size_t disks,
                                       const DofLayout& L)
    : walls_(std::move(walls)), n_(disks), nc_(L.components), cx_(-1), cy_(-1) {
  for (int c = 0; c < L.components; ++c)
    if (L.kind[static_cast<std::size_t>(c)] == DofKind::translation) {
      if (L.axis[static_cast<std::size_t>(c)] == 0) cx_ = c;
      if (L.axis[static_cast<std::size_t>(c)] == 1) cy_ = c;
    }
  if (cx_ < 0 || cy_ < 0) throw std::invalid_argument("wall springs: the layout has no ux, uy");
  for (const WallContact& c : contacts) {
    particle_.push_back(c.particle);
    wall_.push_back(c.wall);
  }
  if (!particle_.empty()) {
    fx_.assign(n_, 0.0);
    fy_.assign(n_, 0.0);
  }
  for (const Wall& w : walls_)
    prev_.emplace_back(w.ux, w.uy);
  comp_prev_.assign(particle_.size(), 0.0);
}

void WallSpringDynamics::set_displacement(std::size_t w, double ux, double uy, bool placed) {
  walls_.at(w).ux = ux;
  walls_.at(w).uy = uy;
  if (placed) prev_.at(w) = {ux, uy}; // the start state: placed, not moved
}

double WallSpringDynamics::update(const MotionState& s, double) {
  const double *ux = s.u[cx_], *uy = s.u[cy_];
  // Few particles touch a wall: serially.
  for (int p : particle_)
    fx_[p] = fy_[p] = 0.0;
  double energy = 0;
  for (std::size_t c = 0; c < particle_.size(); ++c) {
    const Wall& w = walls_[wall_[c]];
    const int p = particle_[c];
    const double comp = wall_compression(w, ux[p], uy[p]);
    fx_[p] += w.kn * comp * w.nx;
    fy_[p] += w.kn * comp * w.ny;
    energy += 0.5 * w.kn * comp * comp;
    // The wall's work as the leapfrog's books have it: a wall moved by `move` since the last
    // step does kn move (comp(n) + comp(n-1)) / 2 on a spring, with the compressions this step
    // and the last one used (then work = change of kinetic + elastic energy exactly, for these
    // linear springs, undamped).
    const double move =
        w.nx * (w.ux - prev_[wall_[c]].first) + w.ny * (w.uy - prev_[wall_[c]].second);
    if (s.step == 0) comp_prev_[c] = comp - move; // the start: placed, not yet moved
    work_ += w.kn * move * 0.5 * (comp + comp_prev_[c]);
    comp_prev_[c] = comp;
  }
  for (std::size_t k = 0; k < walls_.size(); ++k)
    prev_[k] = {walls_[k].ux, walls_[k].uy};
  return energy;
}

void WallSpringDynamics::gather(std::size_t p0, std::size_t p1, double* f) const {
  if (fx_.empty()) return;
  for (std::size_t p = p0; p < p1; ++p, f += nc_) {
    f[cx_] += fx_[p];
    f[cy_] += fy_[p];
  }
}

void WallSpringDynamics::save(SavedState& out) const {
  std::vector<double> walls;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    walls.insert(walls.end(), {walls_[w].ux, walls_[w].uy, prev_[w].first, prev_[w].second});
  out.put("walls/displacement", walls);
  out.put("walls/spring_compression", comp_prev_);
}

void WallSpringDynamics::restore(const SavedState& in) {
  std::vector<double> walls;
  in.take("walls/displacement", walls, 4 * walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    walls_[w].ux = walls[4 * w], walls_[w].uy = walls[4 * w + 1];
    prev_[w] = {walls[4 * w + 2], walls[4 * w + 3]};
  }
  in.take("walls/spring_compression", comp_prev_, particle_.size());
  // The work travels with the run's energy books ('run/energies', slot 5, where checkpoints have
  // always kept it: ExplicitSolver::save puts it there); the solver checks the array's length.
  const std::vector<double>& books = in.reals("run/energies");
  if (books.size() > 5) work_ = books[5];
}

} // namespace bdem
