#include "interactions/segment_wall.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace bdem {
namespace {
const auto nearest = nearest_on_segment;
} // namespace

SegmentContacts::SegmentContacts(std::vector<SegmentWall> walls, double skin, std::size_t disks)
    : walls_(std::move(walls)), skin_(skin), disks_(disks), force_(walls_.size()),
      force_before_(walls_.size()) {
  for (const SegmentWall& w : walls_) {
    const double v[] = {w.ax, w.ay, w.bx, w.by, w.vx, w.vy, w.kn, w.ks, w.friction};
    for (double x : v)
      if (!std::isfinite(x))
        throw std::invalid_argument("wall '" + w.name + "': a value is not finite");
    if (!(w.kn > 0) || w.ks < 0 || w.friction < 0)
      throw std::invalid_argument("wall '" + w.name + "': needs kn > 0, ks >= 0 and friction >= 0");
  }
}

void SegmentContacts::ends(std::size_t w, double t, double& ax, double& ay, double& bx,
                           double& by) const {
  const SegmentWall& s = walls_[w];
  ax = s.ax + s.vx * t, ay = s.ay + s.vy * t;
  bx = s.bx + s.vx * t, by = s.by + s.vy * t;
}

double SegmentContacts::update(const MotionState& s, double dt) {
  const double t = s.time;
  const auto t0 = std::chrono::steady_clock::now();
  if (stale(s, t)) rebuild(s, t);
  detection_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return pass(s, dt, t);
}

void SegmentContacts::start_from(const MotionState& s) {
  rebuild(s, 0.0);
  pass(s, 0.0, 0.0);
}

void SegmentContacts::add_stiffness_bound(const MotionState& s, double* rows) const {
  for (std::size_t k = 0; k < s.n; ++k)
    for (const SegmentWall& w : walls_) {
      const double R = s.radius[k];
      const double bound[3] = {std::sqrt(2.0) * (w.kn + w.ks) + w.ks * R,
                               std::sqrt(2.0) * (w.kn + w.ks) + w.ks * R,
                               w.ks * R * (std::sqrt(2.0) + R)};
      for (int comp = 0; comp < 3; ++comp)
        rows[3 * k + comp] += bound[comp];
    }
}

void SegmentContacts::rebuild(const MotionState& s, double t) {
  const double *x0 = s.x0[0], *y0 = s.x0[1], *ux = s.u[0], *uy = s.u[1];
  std::vector<std::int32_t> nw, nd;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    double ax, ay, bx, by;
    ends(w, t, ax, ay, bx, by);
    for (std::size_t k = 0; k < s.n; ++k) {
      const double x = x0[k] + ux[k], y = y0[k] + uy[k];
      double qx, qy;
      nearest(ax, ay, bx, by, x, y, qx, qy);
      const double reach = s.radius[k] + skin_;
      if ((x - qx) * (x - qx) + (y - qy) * (y - qy) < reach * reach) {
        nw.push_back(static_cast<std::int32_t>(w));
        nd.push_back(static_cast<std::int32_t>(k));
      }
    }
  }
  std::vector<double> fs(nw.size(), 0.0); // carried over for pairs still listed
  for (std::size_t o = 0, c = 0; o < wall_.size() && c < nw.size();) {
    if (wall_[o] == nw[c] && disk_[o] == nd[c])
      fs[c++] = fs_[o++];
    else if (wall_[o] < nw[c] || (wall_[o] == nw[c] && disk_[o] < nd[c]))
      ++o;
    else
      ++c;
  }
  wall_.swap(nw);
  disk_.swap(nd);
  fs_.swap(fs);
  fn_.assign(wall_.size(), 0.0);
  nodal_.assign(wall_.size(), Nodal{0, 0, 0});
  index_pairs(s.n);
  xb_.resize(s.n);
  yb_.resize(s.n);
  for (std::size_t k = 0; k < s.n; ++k) {
    xb_[k] = x0[k] + ux[k];
    yb_[k] = y0[k] + uy[k];
  }
  t_built_ = t;
  valid_ = true;
}

void SegmentContacts::index_pairs(std::size_t n) {
  inc_ptr_.assign(n + 1, 0);
  for (std::int32_t k : disk_)
    ++inc_ptr_[k + 1];
  for (std::size_t k = 0; k < n; ++k)
    inc_ptr_[k + 1] += inc_ptr_[k];
  inc_.resize(wall_.size());
  std::vector<long> fill(inc_ptr_.begin(), inc_ptr_.end() - 1);
  for (std::size_t c = 0; c < disk_.size(); ++c)
    inc_[fill[disk_[c]]++] = static_cast<std::uint32_t>(c);
}

void SegmentContacts::save(SavedState& out) const {
  out.put("segments/wall", wall_);
  out.put("segments/disk", disk_);
  out.put("segments/shear", fs_);
  out.put("segments/normal", fn_);
  std::vector<double> nodal, force;
  for (const Nodal& g : nodal_)
    nodal.insert(nodal.end(), {g.fx, g.fy, g.m});
  for (std::size_t w = 0; w < force_.size(); ++w)
    force.insert(force.end(),
                 {force_[w].fx, force_[w].fy, force_before_[w].fx, force_before_[w].fy});
  out.put("segments/nodal", nodal);
  out.put("segments/force", force);
  out.put("segments/x_built", xb_);
  out.put("segments/y_built", yb_);
  out.put("segments/t_built", t_built_);
  out.put_count("segments/valid", valid_);
  out.put_count("segments/touching", static_cast<std::int64_t>(touching_));
  out.put("segments/work", std::vector<double>{work_, work_pending_});
  out.put("segments/dissipated", std::vector<double>{dissipated_, slip_pending_});
}

void SegmentContacts::restore(const SavedState& in) {
  const std::size_t disks = disks_;
  const std::size_t m = in.ints("segments/wall").size();
  in.take("segments/wall", wall_, m);
  in.take("segments/disk", disk_, m);
  for (std::size_t c = 0; c < m; ++c)
    if (wall_[c] < 0 || static_cast<std::size_t>(wall_[c]) >= walls_.size() || disk_[c] < 0 ||
        static_cast<std::size_t>(disk_[c]) >= disks)
      throw CheckpointError(
          "'segments/wall', 'segments/disk': wall contact " + std::to_string(c) + " joins wall " +
          std::to_string(wall_[c]) + " and disk " + std::to_string(disk_[c]) + ", the model has " +
          std::to_string(walls_.size()) + " walls and " + std::to_string(disks) + " disks");
  in.take("segments/shear", fs_, m);
  in.take("segments/normal", fn_, m);
  std::vector<double> nodal, force;
  in.take("segments/nodal", nodal, 3 * m);
  in.take("segments/force", force, 4 * walls_.size());
  nodal_.resize(m);
  for (std::size_t c = 0; c < m; ++c)
    nodal_[c] = {nodal[3 * c], nodal[3 * c + 1], nodal[3 * c + 2]};
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    force_[w] = {force[4 * w], force[4 * w + 1]};
    force_before_[w] = {force[4 * w + 2], force[4 * w + 3]};
  }
  in.take("segments/x_built", xb_, in.reals("segments/x_built").empty() ? 0 : disks);
  in.take("segments/y_built", yb_, xb_.size());
  t_built_ = in.scalar("segments/t_built");
  valid_ = in.count_in("segments/valid", 0, 1) != 0;
  touching_ = static_cast<std::size_t>(in.count_in("segments/touching", 0, static_cast<long>(m)));
  std::vector<double> work;
  in.take("segments/work", work, 2);
  work_ = work[0], work_pending_ = work[1];
  std::vector<double> slip;
  in.take("segments/dissipated", slip, 2);
  dissipated_ = slip[0], slip_pending_ = slip[1];
  index_pairs(disks);
}

bool SegmentContacts::stale(const MotionState& s, double t) const {
  if (!valid_ || xb_.size() != s.n) return true;
  const double *x0 = s.x0[0], *y0 = s.x0[1], *ux = s.u[0], *uy = s.u[1];
  // Every step, over every disk: in parallel as the contacts' check is (a max: the same on any
  // thread count).
  double d2 = 0, wall = 0;
  const long n = static_cast<long>(s.n);
#pragma omp parallel for reduction(max : d2) schedule(static) if (n > 32768)
  for (long k = 0; k < n; ++k) {
    const double ex = x0[k] + ux[k] - xb_[k], ey = y0[k] + uy[k] - yb_[k];
    d2 = std::max(d2, ex * ex + ey * ey);
  }
  for (const SegmentWall& w : walls_)
    wall = std::max(wall, std::hypot(w.vx, w.vy) * std::abs(t - t_built_));
  return std::sqrt(d2) + wall >= 0.5 * skin_;
}

double SegmentContacts::pass(const MotionState& s, double dt, double t) {
  const double *x0 = s.x0[0], *y0 = s.x0[1], *ux = s.u[0], *uy = s.u[1];
  const double *vx = s.v[0], *vy = s.v[1], *om = s.v[2];
  double energy = 0, slip = 0;
  touching_ = 0;
  force_before_.swap(force_);
  std::fill(force_.begin(), force_.end(), WallForce{});
  for (std::size_t c = 0; c < wall_.size(); ++c) {
    const SegmentWall& w = walls_[wall_[c]];
    const int k = disk_[c];
    energy += 0.5 * fn_[c] * fn_[c] / w.kn + (w.ks > 0 ? 0.5 * fs_[c] * fs_[c] / w.ks : 0.0);
    double ax, ay, bx, by, qx, qy;
    ends(static_cast<std::size_t>(wall_[c]), t, ax, ay, bx, by);
    const double x = x0[k] + ux[k], y = y0[k] + uy[k], R = s.radius[k];
    nearest(ax, ay, bx, by, x, y, qx, qy);
    const double d = std::hypot(x - qx, y - qy), overlap = R - d;
    if (overlap <= 0 || !(d > 0)) { // apart: no force, the shear history ends
      fn_[c] = fs_[c] = 0;
      nodal_[c] = Nodal{0, 0, 0};
      continue;
    }
    ++touching_;
    const double nx = (x - qx) / d, ny = (y - qy) / d, tx = -ny, ty = nx;
    // The disk's surface point at the contact, -R n from its centre, against the wall.
    const double px = vx[k] + om[k] * R * ny - w.vx, py = vy[k] - om[k] * R * nx - w.vy;
    const double normal = w.kn * overlap;
    double shear = fs_[c] - w.ks * (px * tx + py * ty) * dt;
    const double cap = w.friction * normal;
    if (std::abs(shear) > cap) {
      // Friction's work: the disk's work on the spring (trapezoidal in its force) less what it
      // keeps.
      if (w.ks > 0) slip += 0.5 * (std::abs(fs_[c]) + cap) * (std::abs(shear) - cap) / w.ks;
      shear = std::copysign(cap, shear);
    }
    fn_[c] = normal;
    fs_[c] = shear;
    const double fx = normal * nx + shear * tx, fy = normal * ny + shear * ty;
    nodal_[c] = Nodal{fx, fy, -R * shear}; // moment of the force at -R n about the centre
    force_[wall_[c]].fx -= fx;
    force_[wall_[c]].fy -= fy;
  }
  // What moves a wall pushes against the disks' push on it.
  work_ += work_pending_;
  work_pending_ = 0;
  dissipated_ += slip_pending_;
  slip_pending_ = slip;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    work_pending_ -= 0.5 *
                     ((force_[w].fx + force_before_[w].fx) * walls_[w].vx +
                      (force_[w].fy + force_before_[w].fy) * walls_[w].vy) *
                     dt;
  return energy;
}

} // namespace bdem
