#include "interactions/dlsm_dynamics.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "interactions/dlsm.hpp"
#include "parallel/ThreadPartials.hpp"

namespace bdem {
namespace {
// The symmetric 3 x 3 as 6 values xx yy zz xy yz xz, times a vector.
inline void sym_times(const double* s, const double* v, double* out) {
  out[0] = s[0] * v[0] + s[3] * v[1] + s[5] * v[2];
  out[1] = s[3] * v[0] + s[1] * v[1] + s[4] * v[2];
  out[2] = s[5] * v[0] + s[4] * v[1] + s[2] * v[2];
}

// The bond's shear displacement u_s = l (I - n n^T) [eps]_bond n, [eps]_bond the mean of its
// ends' strains (Eq. 25-27). The mean's 1/2 is taken with l at the end: scaling by 2 is exact,
// so the bits are those of l (v - (v . n) n) with v = [eps]_bond n.
[[gnu::always_inline]] inline void shear_displacement(const double* eps_i, const double* eps_j,
                                                      const double* nv, double l, double* us) {
  double e2[6], v2[3]; // twice [eps]_bond, twice v
  for (int c = 0; c < 6; ++c)
    e2[c] = eps_i[c] + eps_j[c];
  sym_times(e2, nv, v2);
  const double vn2 = v2[0] * nv[0] + v2[1] * nv[1] + v2[2] * nv[2], half_l = 0.5 * l;
  for (int r = 0; r < 3; ++r)
    us[r] = half_l * (v2[r] - vn2 * nv[r]);
}
} // namespace

DlsmDynamics::DlsmDynamics(const Model& m)
    : n_(m.particles.size()), m_(m.bonds.size()), kn_(m.law.kn), ks_(m.law.ks), bi_(m.bonds.i),
      bj_(m.bonds.j), inc_(bi_, bj_, n_) {
  if (m.law.dlsm_shear != DlsmShear::Energy)
    throw std::invalid_argument("the explicit DLSM takes the energy-consistent reading only "
                                "(bonds.dlsm_shear = \"energy\"): the pair reading's forces "
                                "conserve no angular momentum and have no energy to check");
  const DlsmBonds law(m); // checks the model, and fits each particle's least squares once
  normal_.resize(3 * m_);
  length_ = m.bonds.length;
  for (std::size_t b = 0; b < m_; ++b) {
    normal_[3 * b] = m.bonds.nx[b], normal_[3 * b + 1] = m.bonds.ny[b];
    normal_[3 * b + 2] = m.bonds.nz[b];
  }
  cloud_ptr_.assign(n_ + 1, 0);
  for (std::size_t p = 0; p < n_; ++p)
    cloud_ptr_[p + 1] = law.cloud_end(p);
  const auto entries = static_cast<std::size_t>(cloud_ptr_[n_]);
  cloud_id_.resize(entries), cloud_w_.resize(3 * entries), held_w_.resize(3 * entries);
  // A cloud is the particle and its bonded neighbours in id order, so the clouds holding q are
  // q's own cloud's particles in the same order (the force pass reads the cloud's ids): entry t
  // of q's cloud, particle p, holds q with the weight q has in p's cloud. Each particle's own:
  // on the threads. A p whose cloud lacks q would be a bond one way only.
  const long n = static_cast<long>(n_);
  long asymmetric = n;
#pragma omp parallel for schedule(static) reduction(min : asymmetric) if (n > 4096)
  for (long q = 0; q < n; ++q) {
    for (long e = law.cloud_begin(q); e < law.cloud_end(q); ++e) {
      const auto k = static_cast<std::size_t>(e);
      cloud_id_[k] = law.cloud_id(e);
      for (int r = 0; r < 3; ++r)
        cloud_w_[3 * k + r] = law.cloud_weight(e)[r];
    }
    for (long e = law.cloud_begin(q); e < law.cloud_end(q); ++e) {
      const std::int32_t p = law.cloud_id(e);
      long lo = law.cloud_begin(p), hi = law.cloud_end(p); // q in p's cloud (ids ascending)
      while (lo < hi) {
        const long mid = (lo + hi) / 2;
        if (law.cloud_id(mid) < q)
          lo = mid + 1;
        else
          hi = mid;
      }
      if (lo == law.cloud_end(p) || law.cloud_id(lo) != q) {
        asymmetric = std::min(asymmetric, q);
        break;
      }
      for (int r = 0; r < 3; ++r)
        held_w_[3 * static_cast<std::size_t>(e) + r] = law.cloud_weight(lo)[r];
    }
  }
  if (asymmetric < n)
    throw std::logic_error("DlsmDynamics: the clouds are not symmetric (a bond one way only?)");
  eps_.assign(6 * n_, 0.0), sigma_.assign(6 * n_, 0.0), force_.assign(3 * n_, 0.0);
  fn_.assign(m_, 0.0), record_.assign(kRecord * m_, 0.0);
  broken_.assign(m_, BondBreak::none);
}

double DlsmDynamics::compute(const MotionState& s) {
  const double *ux = s.u[0], *uy = s.u[1], *uz = s.u[2];
  const long n = static_cast<long>(n_), m = static_cast<long>(m_);
  const bool threads = n > 4096;
  ThreadPartials part(omp_get_max_threads());
  // Raw pointers and constants in locals: the passes' stores through double* would otherwise
  // make the compiler reload every vector's start and the members kn_, ks_ each iteration.
  const long *cloud_ptr = cloud_ptr_.data(), *inc_ptr = inc_.ptr.data();
  const std::int32_t *cloud_id = cloud_id_.data(), *bi = bi_.data(), *bj = bj_.data();
  const std::uint32_t* inc_entry = inc_.entry.data();
  const double *cloud_w = cloud_w_.data(), *held_w = held_w_.data();
  const double *normal = normal_.data(), *length = length_.data();
  double *eps = eps_.data(), *sigma = sigma_.data(), *fn_out = fn_.data();
  double *record = record_.data(), *force = force_.data();
  const double kn = kn_, ks = ks_, half_kn = 0.5 * kn_, half_ks = 0.5 * ks_;
  // One parallel region (a fork a step, not four), the passes split by omp for's barriers.
#pragma omp parallel if (threads)
  {
#pragma omp for schedule(static)
    for (long p = 0; p < n; ++p) { // 1: local strains
      double G[9] = {};
      for (long e = cloud_ptr[p]; e < cloud_ptr[p + 1]; ++e) {
        const std::int32_t q = cloud_id[e];
        const double u[3] = {ux[q], uy[q], uz[q]}, *w = cloud_w + 3 * e;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            G[3 * r + c] += u[r] * w[c];
      }
      double* ep = eps + 6 * p;
      ep[0] = G[0], ep[1] = G[4], ep[2] = G[8];
      ep[3] = 0.5 * (G[1] + G[3]), ep[4] = 0.5 * (G[5] + G[7]), ep[5] = 0.5 * (G[2] + G[6]);
    }
    double energy = 0, sum = 0;
#pragma omp for schedule(static)
    for (long b = 0; b < m; ++b) { // 2: bond forces and dual stresses
      const std::int32_t i = bi[b], j = bj[b];
      const double* nv = normal + 3 * b;
      const double l = length[b];
      double us[3];
      shear_displacement(eps + 6 * i, eps + 6 * j, nv, l, us);
      const double un = (ux[j] - ux[i]) * nv[0] + (uy[j] - uy[i]) * nv[1] + (uz[j] - uz[i]) * nv[2];
      const double fn = kn * un;
      fn_out[b] = fn;
      const double fs0 = ks * us[0], fs1 = ks * us[1], fs2 = ks * us[2];
      // The bond's record for pass 3: half its dual stress S_b = ks l sym(u_s n^T) (each end's
      // share), and its normal force on i. The halves and quarters are exact scalings.
      const double a = ks * l, h = 0.5 * a, q = 0.25 * a;
      double* rec = record + kRecord * b;
      rec[0] = h * us[0] * nv[0], rec[1] = h * us[1] * nv[1], rec[2] = h * us[2] * nv[2];
      rec[3] = q * (us[0] * nv[1] + us[1] * nv[0]);
      rec[4] = q * (us[1] * nv[2] + us[2] * nv[1]);
      rec[5] = q * (us[0] * nv[2] + us[2] * nv[0]);
      rec[6] = fn * nv[0], rec[7] = fn * nv[1], rec[8] = fn * nv[2];
      energy += half_kn * un * un + half_ks * (us[0] * us[0] + us[1] * us[1] + us[2] * us[2]);
      sum += std::sqrt(fn * fn + (fs0 * fs0 + fs1 * fs1 + fs2 * fs2));
    }
    part.sum[omp_get_thread_num()] = energy;
    part.sum2[omp_get_thread_num()] = sum;
#pragma omp for schedule(static)
    for (long p = 0; p < n; ++p) { // 3: d E / d [eps]_p and the bonds' normal forces on p
      double sg[6] = {0, 0, 0, 0, 0, 0}, f[3] = {0, 0, 0};
      for (long e = inc_ptr[p]; e < inc_ptr[p + 1]; ++e) {
        const std::uint32_t entry = inc_entry[e];
        const double* rec = record + kRecord * BondIncidence::bond(entry);
        for (int c = 0; c < 6; ++c)
          sg[c] += rec[c];
        if (BondIncidence::is_j(entry)) // tension pulls i to j
          f[0] -= rec[6], f[1] -= rec[7], f[2] -= rec[8];
        else
          f[0] += rec[6], f[1] += rec[7], f[2] += rec[8];
      }
      for (int c = 0; c < 6; ++c)
        sigma[6 * p + c] = sg[c];
      for (int r = 0; r < 3; ++r)
        force[3 * p + r] = f[r];
    }
#pragma omp for schedule(static)
    for (long p = 0; p < n; ++p) { // 4: minus the chain rule through the clouds holding p
      double f[3] = {force[3 * p], force[3 * p + 1], force[3 * p + 2]};
      // The clouds holding p are p's own cloud's particles (bonds join both ways, p is in its
      // own), in the same order: w_qp is held_w_ at p's cloud entries.
      for (long e = cloud_ptr[p]; e < cloud_ptr[p + 1]; ++e) {
        double g[3];
        sym_times(sigma + 6 * static_cast<std::size_t>(cloud_id[e]), held_w + 3 * e, g);
        f[0] -= g[0], f[1] -= g[1], f[2] -= g[2];
      }
      for (int r = 0; r < 3; ++r)
        force[3 * p + r] = f[r];
    }
  }
  shear_from_strains_ = true;
  mean_force_ = m_ ? part.total2() / static_cast<double>(m_) : 0.0;
  return part.total();
}

double DlsmDynamics::update(const MotionState& s, double) {
  if (s.components != 3) throw std::invalid_argument("the DLSM acts on ux, uy, uz");
  const double at_start = energy_;
  energy_ = compute(s);
  return at_start;
}

void DlsmDynamics::gather(std::size_t p0, std::size_t p1, double* f) const {
  for (std::size_t p = p0; p < p1; ++p, f += 3)
    for (int r = 0; r < 3; ++r)
      f[r] += force_[3 * p + r];
}

void DlsmDynamics::start_from(const MotionState& s, const std::vector<BondForce>& F) {
  if (F.size() != m_) throw std::invalid_argument("start_from: expected a force per bond");
  energy_ = compute(s);
}

std::vector<double> DlsmDynamics::shear_forces() const {
  if (!shear_from_strains_) return fs_; // restored, no step since
  std::vector<double> fs(3 * m_);
  const long m = static_cast<long>(m_);
#pragma omp parallel for schedule(static) if (m > 32768)
  for (long b = 0; b < m; ++b) {
    double us[3];
    shear_displacement(&eps_[6 * bi_[b]], &eps_[6 * bj_[b]], &normal_[3 * b], length_[b], us);
    for (int r = 0; r < 3; ++r)
      fs[3 * b + r] = ks_ * us[r];
  }
  return fs;
}

std::vector<BondForce> DlsmDynamics::forces() const {
  const std::vector<double> fs = shear_forces();
  std::vector<BondForce> f(m_);
  for (std::size_t b = 0; b < m_; ++b) {
    const double* v = &fs[3 * b];
    f[b] = {fn_[b], std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), 0.0};
  }
  return f;
}

bool DlsmDynamics::add_stiffness_bound(const std::uint8_t* free, double* rows) const {
  const auto is_free = [&](std::int32_t q, int d) { return (free[q] >> d & 1u) != 0; };
  // Each particle's own 3 x 3 block of K, summed with its signs (its bonds' contributions cancel
  // in part: the diagonals' xy entries, for one); the blocks coupling two particles bounded bond
  // by bond, |K_b| <= |B_b|^T |D_b| |B_b|, and only their free columns counted.
  std::vector<double> self(9 * n_, 0.0);
  // The bond's tuple: every particle of the two clouds, with a_q = (w_iq + w_jq) / 2, the
  // weight of u_q in [eps]_bond = sym(sum_q u_q a_q^T).
  std::vector<std::int32_t> ids;
  std::vector<double> a, B; // 3 per tuple entry; 9 per entry: B_s,q (row-major, 3 x 3)
  const double ks = std::abs(ks_);
  for (std::size_t b = 0; b < m_; ++b) {
    const std::int32_t ends[2] = {bi_[b], bj_[b]};
    const double* nv = &normal_[3 * b];
    // Normal spring: B_n = -n^T at i, +n^T at j; kn n n^T on each end's own block, -kn n n^T
    // between them.
    for (int e = 0; e < 2; ++e) {
      const std::int32_t p = ends[e], q = ends[1 - e];
      double other = 0;
      for (int d = 0; d < 3; ++d)
        if (is_free(q, d)) other += std::abs(nv[d]);
      for (int r = 0; r < 3; ++r) {
        for (int d = 0; d < 3; ++d)
          self[9 * static_cast<std::size_t>(p) + 3 * r + d] += kn_ * nv[r] * nv[d];
        rows[3 * static_cast<std::size_t>(p) + r] += kn_ * std::abs(nv[r]) * other;
      }
    }
    ids.clear(), a.clear();
    for (const std::int32_t p : ends)
      for (long e = cloud_ptr_[p]; e < cloud_ptr_[p + 1]; ++e) {
        const std::int32_t q = cloud_id_[e];
        std::size_t k = 0;
        while (k < ids.size() && ids[k] != q)
          ++k;
        if (k == ids.size()) ids.push_back(q), a.insert(a.end(), {0.0, 0.0, 0.0});
        for (int r = 0; r < 3; ++r)
          a[3 * k + r] += 0.5 * cloud_w_[3 * e + r];
      }
    // u_s = l (I - n n^T) [eps]_bond n = sum_q B_s,q u_q, B_s,q = l/2 P ((a_q . n) I + a_q n^T).
    const double l = length_[b];
    B.assign(9 * ids.size(), 0.0);
    double s[3] = {0, 0, 0}; // each u_s row's sum of |B| over the free columns
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const double* aq = &a[3 * k];
      const double an = aq[0] * nv[0] + aq[1] * nv[1] + aq[2] * nv[2];
      double M[9];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          M[3 * r + c] = (r == c ? an : 0.0) + aq[r] * nv[c];
      for (int c = 0; c < 3; ++c) {
        const double nM = nv[0] * M[c] + nv[1] * M[3 + c] + nv[2] * M[6 + c];
        for (int r = 0; r < 3; ++r) {
          const double v = 0.5 * l * (M[3 * r + c] - nv[r] * nM);
          B[9 * k + 3 * r + c] = v;
          if (is_free(ids[k], c)) s[r] += std::abs(v);
        }
      }
    }
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const auto q = static_cast<std::size_t>(ids[k]);
      const double* Bq = &B[9 * k];
      double own[3] = {0, 0, 0}; // each row's |B| over q's own free columns
      for (int r = 0; r < 3; ++r)
        for (int d = 0; d < 3; ++d)
          if (is_free(ids[k], d)) own[r] += std::abs(Bq[3 * r + d]);
      for (int c = 0; c < 3; ++c) {
        double off = 0;
        for (int r = 0; r < 3; ++r) {
          off += std::abs(Bq[3 * r + c]) * (s[r] - own[r]);
          for (int d = 0; d < 3; ++d)
            self[9 * q + 3 * c + d] += ks_ * Bq[3 * r + c] * Bq[3 * r + d];
        }
        rows[3 * q + c] += ks * off;
      }
    }
  }
  for (std::size_t p = 0; p < n_; ++p)
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d)
        if (is_free(static_cast<std::int32_t>(p), d))
          rows[3 * p + c] += std::abs(self[9 * p + 3 * c + d]);
  return true;
}

void DlsmDynamics::save(SavedState& out) const {
  // Everything a step reads back follows from the displacements but the forces gathered next
  // and the energy at the step's start: those two.
  out.put("bonds/dlsm_force", force_);
  out.put("bonds/normal", fn_);
  out.put("bonds/dlsm_shear", shear_forces());
  out.put("bonds/dlsm_energy", energy_);
}

void DlsmDynamics::restore(const SavedState& in) {
  in.take("bonds/dlsm_force", force_, 3 * n_);
  in.take("bonds/normal", fn_, m_);
  in.take("bonds/dlsm_shear", fs_, 3 * m_);
  shear_from_strains_ = false;
  std::vector<double> e;
  in.take("bonds/dlsm_energy", e, 1);
  energy_ = e[0];
  const std::vector<double>& books = in.reals("run/energies");
  if (books.size() > 3) mean_force_ = books[3];
}

} // namespace bdem
