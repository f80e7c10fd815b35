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
