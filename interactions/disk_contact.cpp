#include "interactions/disk_contact.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "interactions/bonded_disk.hpp"
#include "model/Bonds.hpp"

namespace bdem {
namespace {
constexpr long parallel_min = 8192; // pairs; below, one thread's pass beats waking the others

// A contact's springs are the bonded-disk law's normal and shear springs, without bending.
BondedDiskLaw contact_law(const ContactParams& p) {
  BondLawParams law;
  law.kn = p.kn;
  law.ks = p.ks;
  return BondedDiskLaw(law);
}
const BondFrame no_bending{0, 0, 0, 0, 0.0}; // d_b = 0: what the energy reads of a frame
} // namespace

double Contacts::update(const MotionState& s, double dt) {
  if (bonds_.newly_broken() > 0) invalidate(); // the broken bonds' pairs are candidates now
  const auto t0 = std::chrono::steady_clock::now();
  if (stale(s)) rebuild(s);
  detection_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return pass(s, dt);
}

void Contacts::rebuild(const MotionState& s) {
  const std::size_t n = s.n;
  const double *x0 = s.x0[0], *y0 = s.x0[1], *ux = s.u[0], *uy = s.u[1];
  Particles now; // where the disks are: find_bonds lists every pair within the skin
  now.x.resize(n), now.y.resize(n), now.radius.assign(s.radius, s.radius + n);
  for (std::size_t k = 0; k < n; ++k) {
    now.x[k] = x0[k] + ux[k];
    now.y[k] = y0[k] + uy[k];
    if (!std::isfinite(now.x[k]) || !std::isfinite(now.y[k]))
      throw std::runtime_error("explicit run: disk " + std::to_string(k) +
                               " has a non-finite position (the run blew up)");
  }
  const Bonds near = find_bonds(now, skin_); // sorted by (i, j)
  std::vector<std::int32_t> ni, nj;
  for (std::size_t c = 0; c < near.size(); ++c)
    if (!bonds_.joins(near.i[c], near.j[c])) {
      ni.push_back(near.i[c]);
      nj.push_back(near.j[c]);
    }
  // The shear force of every pair still listed carries over (both lists are sorted by (i, j)).
  std::vector<double> fs(ni.size(), 0.0);
  for (std::size_t o = 0, c = 0; o < pi_.size() && c < ni.size();) {
    if (pi_[o] == ni[c] && pj_[o] == nj[c])
      fs[c++] = fs_[o++];
    else if (pi_[o] < ni[c] || (pi_[o] == ni[c] && pj_[o] < nj[c]))
      ++o;
    else
      ++c;
  }
  pi_.swap(ni);
  pj_.swap(nj);
  fs_.swap(fs);
  fn_.assign(pi_.size(), 0.0);
  ref_.resize(pi_.size());
  for (std::size_t c = 0; c < pi_.size(); ++c) {
    const int i = pi_[c], j = pj_[c];
    const double d0 = std::hypot(x0[j] - x0[i], y0[j] - y0[i]);
    ref_[c] = std::max(0.0, s.radius[i] + s.radius[j] - d0);
  }
  nodal_.assign(pi_.size(), Nodal{0, 0, 0, 0});
  index_pairs(n);
  xb_.swap(now.x);
  yb_.swap(now.y);
  valid_ = true;
  ++rebuilds_;
}

void Contacts::index_pairs(std::size_t n) {
  if (2 * pi_.size() + 1 > UINT32_MAX) throw std::length_error("explicit run: too many contacts");
  inc_ptr_.assign(n + 1, 0);
  for (std::size_t c = 0; c < pi_.size(); ++c)
    ++inc_ptr_[pi_[c] + 1], ++inc_ptr_[pj_[c] + 1];
  for (std::size_t k = 0; k < n; ++k)
    inc_ptr_[k + 1] += inc_ptr_[k];
  inc_.resize(inc_ptr_[n]);
  std::vector<long> fill(inc_ptr_.begin(), inc_ptr_.end() - 1);
  for (std::size_t c = 0; c < pi_.size(); ++c) {
    inc_[fill[pi_[c]]++] = static_cast<std::uint32_t>(2 * c);
    inc_[fill[pj_[c]]++] = static_cast<std::uint32_t>(2 * c + 1);
  }
}

void Contacts::save(SavedState& out) const {
  out.put("contacts/i", pi_);
  out.put("contacts/j", pj_);
  out.put("contacts/shear", fs_);
  out.put("contacts/normal", fn_);
  out.put("contacts/reference_overlap", ref_);
  std::vector<double> nodal;
  for (const Nodal& g : nodal_)
    nodal.insert(nodal.end(), {g.fx, g.fy, g.mi, g.mj});
  out.put("contacts/nodal", nodal);
  out.put("contacts/x_built", xb_);
  out.put("contacts/y_built", yb_);
  out.put_count("contacts/valid", valid_);
  out.put_count("contacts/touching", static_cast<std::int64_t>(touching_));
  out.put_count("contacts/rebuilds", rebuilds_);
  out.put("contacts/dissipated", std::vector<double>{dissipated_, pending_});
}

void Contacts::restore(const SavedState& in) {
  const std::size_t disks = disks_;
  const std::size_t m = in.ints("contacts/i").size();
  in.take("contacts/i", pi_, m);
  in.take("contacts/j", pj_, m);
  in.take("contacts/shear", fs_, m);
  in.take("contacts/normal", fn_, m);
  in.take("contacts/reference_overlap", ref_, m);
  std::vector<double> nodal;
  in.take("contacts/nodal", nodal, 4 * m);
  nodal_.resize(m);
  for (std::size_t c = 0; c < m; ++c)
    nodal_[c] = {nodal[4 * c], nodal[4 * c + 1], nodal[4 * c + 2], nodal[4 * c + 3]};
  // The build positions are every disk's, or none before the first build.
  in.take("contacts/x_built", xb_, in.reals("contacts/x_built").empty() ? 0 : disks);
  in.take("contacts/y_built", yb_, xb_.size());
  for (std::size_t c = 0; c < m; ++c)
    if (pi_[c] < 0 || pj_[c] < 0 || pi_[c] == pj_[c] ||
        static_cast<std::size_t>(std::max(pi_[c], pj_[c])) >= disks)
      throw CheckpointError("'contacts/i', 'contacts/j': contact " + std::to_string(c) +
                            " joins disks " + std::to_string(pi_[c]) + " and " +
                            std::to_string(pj_[c]) + ", the model has " + std::to_string(disks));
  valid_ = in.count_in("contacts/valid", 0, 1) != 0;
  touching_ = static_cast<std::size_t>(in.count_in("contacts/touching", 0, static_cast<long>(m)));
  rebuilds_ = in.count_in("contacts/rebuilds", 0, std::numeric_limits<std::int64_t>::max());
  std::vector<double> d;
  in.take("contacts/dissipated", d, 2);
  dissipated_ = d[0], pending_ = d[1];
  index_pairs(disks);
}

bool Contacts::stale(const MotionState& s) const {
  if (!valid_ || xb_.size() != s.n) return true;
  const double *x0 = s.x0[0], *y0 = s.x0[1], *ux = s.u[0], *uy = s.u[1];
  double d2 = 0;
  const long n = static_cast<long>(s.n);
#pragma omp parallel for reduction(max : d2) schedule(static) if (n > 4 * parallel_min)
  for (long k = 0; k < n; ++k) {
    const double ex = x0[k] + ux[k] - xb_[k], ey = y0[k] + uy[k] - yb_[k];
    d2 = std::max(d2, ex * ex + ey * ey);
  }
  // Two disks each moving half the skin towards each other close the whole skin.
  return std::sqrt(d2) >= 0.5 * skin_;
}

double Contacts::pass(const MotionState& s, double dt) {
  const BondedDiskLaw law = contact_law(p_);
  const long m = static_cast<long>(pi_.size());
  const double *x0 = s.x0[0], *y0 = s.x0[1], *ux = s.u[0], *uy = s.u[1], *r = s.radius;
  const double *vx = s.v[0], *vy = s.v[1], *w = s.v[2];
  const int threads = omp_get_max_threads();
  std::vector<double> energy(threads, 0.0), slip(threads, 0.0);
  std::vector<std::size_t> touch(threads, 0);
  const double kn = p_.kn, ks = p_.ks, mu = p_.friction;
#pragma omp parallel if (m > parallel_min)
  {
    const int t = omp_get_thread_num();
    double e = 0, work = 0;
    std::size_t on = 0;
#pragma omp for schedule(static)
    for (long c = 0; c < m; ++c) {
      e += law.energy(no_bending, BondForce{fn_[c], fs_[c], 0.0});
      const int i = pi_[c], j = pj_[c];
      const double dx = (x0[j] + ux[j]) - (x0[i] + ux[i]);
      const double dy = (y0[j] + uy[j]) - (y0[i] + uy[i]);
      // Overlap beyond the reference packing's: a packing's overlapping neighbours (a random
      // packing keeps up to 1% of the mean radius) start unloaded, as their bonds do.
      const double d = std::sqrt(dx * dx + dy * dy);
      const double overlap = r[i] + r[j] - d - ref_[c];
      if (overlap <= 0 || !(d > 0)) { // apart: no force, and the shear history ends
        fn_[c] = fs_[c] = 0;
        nodal_[c] = Nodal{0, 0, 0, 0};
        continue;
      }
      ++on;
      const double depth = r[i] + r[j] - d; // the contact point is mid-overlap
      const BondFrame f{dx / d, dy / d, r[i] - 0.5 * depth, r[j] - 0.5 * depth, 0.0};
      const double qi[3] = {vx[i], vy[i], w[i]}, qj[3] = {vx[j], vy[j], w[j]};
      const double normal = kn * overlap;
      double shear = fs_[c] + ks * BondedDiskLaw::strain(f, qi, qj).shear * dt;
      const double cap = mu * normal;
      if (std::abs(shear) > cap) { // sliding: the excess is friction's work
        // Friction's work: the disks' work on the spring (trapezoidal in its force, from the
        // last step's to the cap) less the energy it keeps.
        work += ks > 0 ? 0.5 * (std::abs(fs_[c]) + cap) * (std::abs(shear) - cap) / ks : 0.0;
        shear = std::copysign(cap, shear);
      }
      fn_[c] = normal;
      fs_[c] = shear;
      double gi[3], gj[3];
      BondedDiskLaw::internal_forces(f, BondForce{-normal, shear, 0.0}, gi, gj);
      nodal_[c] = Nodal{-gi[0], -gi[1], -gi[2], -gj[2]};
    }
    energy[t] = e;
    slip[t] = work;
    touch[t] = on;
  }
  double total = 0;
  touching_ = 0;
  // Friction's work over [n, n+1] joins the books at the next pass, which holds the energies at
  // n + 1 (this pass returns those at n).
  dissipated_ += pending_;
  pending_ = 0;
  for (int t = 0; t < threads; ++t) {
    total += energy[t];
    pending_ += slip[t];
    touching_ += touch[t];
  }
  return total;
}

void Contacts::add_stiffness_bound(const MotionState& s, double* rows) const {
  const BondedDiskLaw law = contact_law(p_);
  const double *x0 = s.x0[0], *y0 = s.x0[1], *ux = s.u[0], *uy = s.u[1], *r = s.radius;
  for (std::size_t c = 0; c < pi_.size(); ++c) {
    const int i = pi_[c], j = pj_[c];
    const double dx = (x0[j] + ux[j]) - (x0[i] + ux[i]), dy = (y0[j] + uy[j]) - (y0[i] + uy[i]);
    const double l = std::sqrt(dx * dx + dy * dy);
    if (!(l > 0)) continue;
    const Matrix6 K = law.stiffness(BondFrame{dx / l, dy / l, r[i], r[j], 0.0});
    const int end[2] = {i, j};
    for (int row = 0; row < 6; ++row) {
      double sum = 0;
      for (int q = 0; q < 6; ++q)
        sum += std::abs(K(row, q));
      rows[3 * end[row / 3] + row % 3] += sum;
    }
  }
  const double h = std::sqrt(0.5);
  for (std::size_t k = 0; k < s.n; ++k) {
    const Matrix6 K = law.stiffness(BondFrame{h, h, r[k], r[k], 0.0});
    for (int comp = 0; comp < 3; ++comp) {
      double sum = 0;
      for (int q = 0; q < 6; ++q)
        sum += std::abs(K(comp, q));
      rows[3 * k + comp] = std::max(rows[3 * k + comp], sum);
    }
  }
}

std::vector<Contacts::PairForce> Contacts::forces() const {
  std::vector<PairForce> out;
  for (std::size_t c = 0; c < pi_.size(); ++c)
    if (fn_[c] > 0) out.push_back({pi_[c], pj_[c], fn_[c], fs_[c]});
  return out;
}

} // namespace bdem
