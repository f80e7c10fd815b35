#include "interactions/dlsm_dynamics.hpp"

#include <omp.h>

#include <cmath>
#include <stdexcept>

#include "interactions/dlsm.hpp"
#include "parallel/ThreadPartials.hpp"

namespace bdem {
namespace {
// The symmetric 3 x 3 as 6 values xx yy zz xy yz xz, times a vector.
void sym_times(const double* s, const double* v, double* out) {
  out[0] = s[0] * v[0] + s[3] * v[1] + s[5] * v[2];
  out[1] = s[3] * v[0] + s[1] * v[1] + s[4] * v[2];
  out[2] = s[5] * v[0] + s[4] * v[1] + s[2] * v[2];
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
  held_ptr_.assign(n_ + 1, 0);
  for (std::size_t p = 0; p < n_; ++p) {
    cloud_ptr_[p + 1] = law.cloud_end(p);
    for (long e = law.cloud_begin(p); e < law.cloud_end(p); ++e)
      ++held_ptr_[static_cast<std::size_t>(law.cloud_id(e)) + 1];
  }
  for (std::size_t p = 0; p < n_; ++p)
    held_ptr_[p + 1] += held_ptr_[p];
  const auto entries = static_cast<std::size_t>(cloud_ptr_[n_]);
  cloud_id_.resize(entries), cloud_w_.resize(3 * entries);
  held_id_.resize(entries), held_w_.resize(3 * entries);
  std::vector<long> fill(held_ptr_.begin(), held_ptr_.end() - 1);
  for (std::size_t p = 0; p < n_; ++p)
    for (long e = law.cloud_begin(p); e < law.cloud_end(p); ++e) {
      const auto k = static_cast<std::size_t>(e);
      const std::int32_t q = law.cloud_id(e);
      const double* w = law.cloud_weight(e);
      cloud_id_[k] = q;
      const auto h = static_cast<std::size_t>(fill[static_cast<std::size_t>(q)]++);
      held_id_[h] = static_cast<std::int32_t>(p);
      for (int r = 0; r < 3; ++r)
        cloud_w_[3 * k + r] = w[r], held_w_[3 * h + r] = w[r];
    }
  eps_.assign(6 * n_, 0.0), sigma_.assign(6 * n_, 0.0), force_.assign(3 * n_, 0.0);
  fn_.assign(m_, 0.0), fs_.assign(3 * m_, 0.0), S_.assign(6 * m_, 0.0);
  broken_.assign(m_, BondBreak::none);
}

double DlsmDynamics::compute(const MotionState& s) {
  const double *ux = s.u[0], *uy = s.u[1], *uz = s.u[2];
  const long n = static_cast<long>(n_), m = static_cast<long>(m_);
  const bool threads = n > 4096;
#pragma omp parallel for schedule(static) if (threads)
  for (long p = 0; p < n; ++p) { // 1: local strains
    double G[9] = {};
    for (long e = cloud_ptr_[p]; e < cloud_ptr_[p + 1]; ++e) {
      const std::int32_t q = cloud_id_[e];
      const double u[3] = {ux[q], uy[q], uz[q]}, *w = &cloud_w_[3 * e];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          G[3 * r + c] += u[r] * w[c];
    }
    double* eps = &eps_[6 * p];
    eps[0] = G[0], eps[1] = G[4], eps[2] = G[8];
    eps[3] = 0.5 * (G[1] + G[3]), eps[4] = 0.5 * (G[5] + G[7]), eps[5] = 0.5 * (G[2] + G[6]);
  }
  ThreadPartials part(omp_get_max_threads());
#pragma omp parallel if (threads)
  {
    double energy = 0, sum = 0;
#pragma omp for schedule(static)
    for (long b = 0; b < m; ++b) { // 2: bond forces and dual stresses
      const std::int32_t i = bi_[b], j = bj_[b];
      const double* nv = &normal_[3 * b];
      double eb[6], v[3];
      for (int c = 0; c < 6; ++c)
        eb[c] = 0.5 * (eps_[6 * i + c] + eps_[6 * j + c]);
      sym_times(eb, nv, v);
      const double vn = v[0] * nv[0] + v[1] * nv[1] + v[2] * nv[2], l = length_[b];
      double us[3];
      for (int r = 0; r < 3; ++r)
        us[r] = l * (v[r] - vn * nv[r]);
      const double un = (ux[j] - ux[i]) * nv[0] + (uy[j] - uy[i]) * nv[1] + (uz[j] - uz[i]) * nv[2];
      fn_[b] = kn_ * un;
      double fs2 = 0;
      for (int r = 0; r < 3; ++r)
        fs_[3 * b + r] = ks_ * us[r], fs2 += fs_[3 * b + r] * fs_[3 * b + r];
      const double a = ks_ * l;
      double* S = &S_[6 * b];
      S[0] = a * us[0] * nv[0], S[1] = a * us[1] * nv[1], S[2] = a * us[2] * nv[2];
      S[3] = 0.5 * a * (us[0] * nv[1] + us[1] * nv[0]);
      S[4] = 0.5 * a * (us[1] * nv[2] + us[2] * nv[1]);
      S[5] = 0.5 * a * (us[0] * nv[2] + us[2] * nv[0]);
      energy += 0.5 * kn_ * un * un + 0.5 * ks_ * (us[0] * us[0] + us[1] * us[1] + us[2] * us[2]);
      sum += std::sqrt(fn_[b] * fn_[b] + fs2);
    }
    part.sum[omp_get_thread_num()] = energy;
    part.sum2[omp_get_thread_num()] = sum;
  }
#pragma omp parallel for schedule(static) if (threads)
  for (long p = 0; p < n; ++p) { // 3: d E / d [eps]_p, half of each of its bonds' S_b
    double* sg = &sigma_[6 * p];
    for (int c = 0; c < 6; ++c)
      sg[c] = 0;
    for (long e = inc_.ptr[p]; e < inc_.ptr[p + 1]; ++e) {
      const double* S = &S_[6 * BondIncidence::bond(inc_.entry[e])];
      for (int c = 0; c < 6; ++c)
        sg[c] += 0.5 * S[c];
    }
  }
#pragma omp parallel for schedule(static) if (threads)
  for (long p = 0; p < n; ++p) { // 4: the forces on the particles
    double f[3] = {0, 0, 0};
    for (long e = inc_.ptr[p]; e < inc_.ptr[p + 1]; ++e) {
      const std::uint32_t entry = inc_.entry[e];
      const std::size_t b = BondIncidence::bond(entry);
      const double sign = BondIncidence::is_j(entry) ? -1.0 : 1.0; // tension pulls i to j
      for (int r = 0; r < 3; ++r)
        f[r] += sign * fn_[b] * normal_[3 * b + r];
    }
    for (long e = held_ptr_[p]; e < held_ptr_[p + 1]; ++e) {
      double g[3];
      sym_times(&sigma_[6 * static_cast<std::size_t>(held_id_[e])], &held_w_[3 * e], g);
      for (int r = 0; r < 3; ++r)
        f[r] -= g[r];
    }
    for (int r = 0; r < 3; ++r)
      force_[3 * p + r] = f[r];
  }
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

std::vector<BondForce> DlsmDynamics::forces() const {
  std::vector<BondForce> f(m_);
  for (std::size_t b = 0; b < m_; ++b) {
    const double* v = &fs_[3 * b];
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
  out.put("bonds/dlsm_shear", fs_);
  out.put("bonds/dlsm_energy", energy_);
}

void DlsmDynamics::restore(const SavedState& in) {
  in.take("bonds/dlsm_force", force_, 3 * n_);
  in.take("bonds/normal", fn_, m_);
  in.take("bonds/dlsm_shear", fs_, 3 * m_);
  std::vector<double> e;
  in.take("bonds/dlsm_energy", e, 1);
  energy_ = e[0];
  const std::vector<double>& books = in.reals("run/energies");
  if (books.size() > 3) mean_force_ = books[3];
}

} // namespace bdem
