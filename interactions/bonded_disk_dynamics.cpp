#include "interactions/bonded_disk_dynamics.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "parallel/ThreadPartials.hpp"

namespace bdem {

BondedDiskDynamics::BondedDiskDynamics(const Model& m)
    : model_(m), law_(m.law), n_(m.particles.size()), m_(m.bonds.size()) {
  if (!m.layout.same_as(DofLayout::disk2d()))
    throw std::invalid_argument("bonded-disk bonds act on disks (ux, uy, theta): the model's "
                                "particles are of another layout");
  const Bonds& B = m.bonds;
  bi_ = B.i;
  bj_ = B.j;
  li_.resize(m_);
  lj_.resize(m_);
  db_.resize(m_);
  for (std::size_t b = 0; b < m_; ++b) {
    const BondFrame f = law_.frame(m, b);
    li_[b] = f.li;
    lj_[b] = f.lj;
    db_[b] = f.db; // sub-spring spacing; the law turns it into the bending stiffness
  }
  for (auto* v : {&fn_, &fs_, &mo_})
    v->assign(m_, 0.0);
  nodal_.assign(m_, Nodal{0, 0, 0, 0});
  broken_.assign(m_, BondBreak::none);
  width_.resize(m_);
  const std::vector<double>& R = m.particles.radius;
  for (std::size_t b = 0; b < m_; ++b)
    width_[b] = 2 * std::min(R[bi_[b]], R[bj_[b]]);
  inc_ = BondIncidence(bi_, bj_, n_);
}

void BondedDiskDynamics::start_from(const MotionState& s, const std::vector<BondForce>& F) {
  if (F.size() != m_) throw std::invalid_argument("start_from: expected a force per bond");
  const double *x0 = s.x0[0], *y0 = s.x0[1], *ux = s.u[0], *uy = s.u[1];
  // The bonds carry the static forces along their normals at u, as an update would leave them.
  for (std::size_t b = 0; b < m_; ++b) {
    const int i = bi_[b], j = bj_[b];
    const double dx = (x0[j] + ux[j]) - (x0[i] + ux[i]);
    const double dy = (y0[j] + uy[j]) - (y0[i] + uy[i]);
    const double l = std::sqrt(dx * dx + dy * dy);
    const BondFrame now{dx / l, dy / l, li_[b], lj_[b], db_[b]};
    fn_[b] = F[b].normal, fs_[b] = F[b].shear, mo_[b] = F[b].moment;
    double gi[3], gj[3];
    BondedDiskLaw::internal_forces(now, F[b], gi, gj);
    nodal_[b] = Nodal{-gi[0], -gi[1], -gi[2], -gj[2]};
  }
}

double BondedDiskDynamics::update(const MotionState& s, double dt) {
  const BondedDiskLaw& law = law_;
  const bool breakable = model_.law.breakable();
  const double *x0 = s.x0[0], *y0 = s.x0[1], *ux = s.u[0], *uy = s.u[1];
  const double *vx = s.v[0], *vy = s.v[1], *w = s.v[2];
  const int threads = omp_get_max_threads();
  ThreadPartials part(threads);
  std::vector<double> released(threads, 0.0);
  std::vector<std::size_t> breaks(threads, 0);
#pragma omp parallel if (m_ > 8192)
  {
    const int t = omp_get_thread_num();
    double sum = 0, energy = 0, lost = 0;
    std::size_t now_broken = 0;
#pragma omp for schedule(static)
    for (long b = 0; b < static_cast<long>(m_); ++b) {
      if (broken_[b] != BondBreak::none) continue; // its pair is a contact now
      const int i = bi_[b], j = bj_[b];
      const double dx = (x0[j] + ux[j]) - (x0[i] + ux[i]);
      const double dy = (y0[j] + uy[j]) - (y0[i] + uy[i]);
      const double qi[3] = {vx[i], vy[i], w[i]}, qj[3] = {vx[j], vy[j], w[j]};
      const double mx = dx - 0.5 * dt * (qj[0] - qi[0]), my = dy - 0.5 * dt * (qj[1] - qi[1]);
      const double lm = std::sqrt(mx * mx + my * my), l = std::sqrt(dx * dx + dy * dy);
      const BondFrame mid{mx / lm, my / lm, li_[b], lj_[b], db_[b]};
      energy += law.energy(mid, BondForce{fn_[b], fs_[b], mo_[b]}); // at n: its d_b is the bond's
      const BondStrain rate = BondedDiskLaw::strain(mid, qi, qj);
      const BondForce inc =
          law.force(mid, BondStrain{rate.normal * dt, rate.shear * dt, rate.rotation * dt});
      const BondForce F{fn_[b] + inc.normal, fs_[b] + inc.shear, mo_[b] + inc.moment};
      const BondFrame now{dx / l, dy / l, li_[b], lj_[b], db_[b]};
      if (breakable) {
        if (const BondBreak how = law.breaks(now, F, width_[b]); how != BondBreak::none) {
          broken_[b] = how;
          ++now_broken;
          // What the books held for it at the step's start (the increment to F never acts on
          // the disks), less a compressed bond's normal part: the contact its pair becomes
          // takes that compression over (exactly for bonds formed touching).
          lost += law.energy(now, BondForce{fn_[b] > 0 ? fn_[b] : 0.0, fs_[b], mo_[b]});
          fn_[b] = fs_[b] = mo_[b] = 0;
          nodal_[b] = Nodal{0, 0, 0, 0};
          continue;
        }
      }
      fn_[b] = F.normal;
      fs_[b] = F.shear;
      mo_[b] = F.moment;
      double gi[3], gj[3];
      BondedDiskLaw::internal_forces(now, F, gi, gj);
      nodal_[b] = Nodal{-gi[0], -gi[1], -gi[2], -gj[2]}; // on i; j gets -fx, -fy and its moment
      sum += std::sqrt(F.normal * F.normal + F.shear * F.shear);
    }
    part.sum[t] = sum;
    part.sum2[t] = energy;
    released[t] = lost;
    breaks[t] = now_broken;
  }
  newly_broken_ = 0;
  for (int t = 0; t < threads; ++t) {
    breakage_energy_ += released[t];
    newly_broken_ += breaks[t];
  }
  broken_count_ += newly_broken_;
  const std::size_t intact = m_ - broken_count_;
  mean_force_ = intact ? part.total() / static_cast<double>(intact) : 0.0;
  return part.total2();
}

void BondedDiskDynamics::gather(std::size_t p0, std::size_t p1, double* f) const {
  for (std::size_t p = p0; p < p1; ++p, f += 3)
    for (long e = inc_.ptr[p]; e < inc_.ptr[p + 1]; ++e) {
      const std::uint32_t entry = inc_.entry[e];
      const Nodal& g = nodal_[BondIncidence::bond(entry)];
      if (!BondIncidence::is_j(entry)) {
        f[0] += g.fx;
        f[1] += g.fy;
        f[2] += g.mi;
      } else {
        f[0] -= g.fx;
        f[1] -= g.fy;
        f[2] += g.mj;
      }
    }
}

bool BondedDiskDynamics::joins(std::int32_t a, std::int32_t b) const {
  return inc_.joins(a, b, bi_, bj_, broken_);
}

std::vector<BondForce> BondedDiskDynamics::forces() const {
  std::vector<BondForce> f(m_);
  for (std::size_t b = 0; b < m_; ++b)
    f[b] = {fn_[b], fs_[b], mo_[b]};
  return f;
}

void BondedDiskDynamics::save(SavedState& out) const {
  out.put("bonds/normal", fn_), out.put("bonds/shear", fs_), out.put("bonds/moment", mo_);
  std::vector<double> nodal;
  for (const Nodal& g : nodal_)
    nodal.insert(nodal.end(), {g.fx, g.fy, g.mi, g.mj});
  out.put("bonds/nodal", nodal);
  std::vector<std::int64_t> broken(m_);
  for (std::size_t b = 0; b < m_; ++b)
    broken[b] = static_cast<std::int64_t>(broken_[b]);
  out.put("bonds/broken", broken);
  out.put_count("bonds/broken_count", static_cast<std::int64_t>(broken_count_));
}

void BondedDiskDynamics::restore(const SavedState& in) {
  in.take("bonds/normal", fn_, m_), in.take("bonds/shear", fs_, m_);
  in.take("bonds/moment", mo_, m_);
  std::vector<double> nodal;
  in.take("bonds/nodal", nodal, 4 * m_);
  for (std::size_t b = 0; b < m_; ++b)
    nodal_[b] = {nodal[4 * b], nodal[4 * b + 1], nodal[4 * b + 2], nodal[4 * b + 3]};
  std::vector<std::int64_t> broken;
  in.take("bonds/broken", broken, m_);
  for (std::size_t b = 0; b < m_; ++b) {
    if (broken[b] < 0 || broken[b] > 2)
      throw CheckpointError("'bonds/broken' of bond " + std::to_string(b) + " is " +
                            std::to_string(broken[b]) + ", not a break kind (0, 1 or 2)");
    broken_[b] = static_cast<BondBreak>(broken[b]);
  }
  const auto broken_now = static_cast<std::int64_t>(std::count_if(
      broken_.begin(), broken_.end(), [](BondBreak k) { return k != BondBreak::none; }));
  if (in.count("bonds/broken_count") != broken_now)
    throw CheckpointError("'bonds/broken_count' is " +
                          std::to_string(in.count("bonds/broken_count")) + ", but 'bonds/broken' " +
                          "flags " + std::to_string(broken_now) + " bonds broken");
  broken_count_ = static_cast<std::size_t>(broken_now);
  newly_broken_ = 0;
  // The mean force and the breakage energy travel with the run's energy books ('run/energies',
  // slots 3 and 4, where checkpoints have always kept them: ExplicitSolver::save puts them
  // there); the solver checks the array's length.
  const std::vector<double>& books = in.reals("run/energies");
  if (books.size() > 4) mean_force_ = books[3], breakage_energy_ = books[4];
}

} // namespace bdem
