// The 3D DLSM's bonds (bonds.law = "dlsm"), both readings of Eq. 28: see dlsm.hpp for the
// kinematics. Everything here is linear in the displacements about the reference state (small
// strain), so a bond is one linear map B from its tuple's displacements to (u_n, u_s) and its
// stiffness is B^T diag(kn, ks, ks, ks) B (energy) or N^T diag(kn, ks, ks, ks) B (pair: the
// forces on i and j only, N = [-I at i, +I at j] for the shear, the normal part as before).
#include "interactions/dlsm.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "interactions/dlsm_dynamics.hpp"
#include "interactions/law_registry.hpp"

namespace bdem {

namespace {
// The inverse of the symmetric 3 x 3 matrix a (row-major), by its adjugate; false when a is
// singular to round-off relative to its size (neighbours in a plane or on a line).
bool invert_symmetric(const double a[9], double inv[9]) {
  inv[0] = a[4] * a[8] - a[5] * a[7];
  inv[1] = a[2] * a[7] - a[1] * a[8];
  inv[2] = a[1] * a[5] - a[2] * a[4];
  inv[4] = a[0] * a[8] - a[2] * a[6];
  inv[5] = a[2] * a[3] - a[0] * a[5];
  inv[8] = a[0] * a[4] - a[1] * a[3];
  inv[3] = inv[1], inv[6] = inv[2], inv[7] = inv[5];
  const double det = a[0] * inv[0] + a[1] * inv[3] + a[2] * inv[6];
  const double scale = (a[0] + a[4] + a[8]) / 3;
  if (!(scale > 0) || !(det > 1e-9 * scale * scale * scale)) return false;
  for (int k = 0; k < 9; ++k)
    inv[k] /= det;
  return true;
}
} // namespace

DlsmBonds::DlsmBonds(const Model& m)
    : m_(m), layout_(DofLayout::point3d()), kn_(m.law.kn), ks_(m.law.ks),
      pair_(m.law.dlsm_shear == DlsmShear::Pair) {
  const std::size_t n = m.particles.size(), nb = m.bonds.size();
  if (!m.layout.same_as(layout_) || m.particles.z.size() != n || m.bonds.nz.size() != nb)
    throw std::invalid_argument("bonds.law = \"dlsm\" acts on 3D points (ux, uy, uz): the model "
                                "needs particles with z, bonds with nz and the layout point3d");
  if (m.part.active() && m.part.halo_layers < dlsm_halo_layers)
    throw std::invalid_argument("bonds.law = \"dlsm\" on a rank's part needs " +
                                std::to_string(dlsm_halo_layers) +
                                " bond layers of ghosts (cut_part_layers), this part has " +
                                std::to_string(m.part.halo_layers));
  // Each particle's bonded neighbours, with the reference offset x_q - x_p of each.
  std::vector<long> ptr(n + 1, 0);
  for (std::size_t b = 0; b < nb; ++b)
    ++ptr[m.bonds.i[b] + 1], ++ptr[m.bonds.j[b] + 1];
  for (std::size_t p = 0; p < n; ++p)
    ptr[p + 1] += ptr[p];
  struct Neighbour {
    std::int32_t id;
    double dx[3];
  };
  std::vector<Neighbour> nbr(static_cast<std::size_t>(ptr[n]));
  {
    std::vector<long> fill(ptr.begin(), ptr.end() - 1);
    for (std::size_t b = 0; b < nb; ++b) {
      const double l = m.bonds.length[b];
      const double d[3] = {l * m.bonds.nx[b], l * m.bonds.ny[b], l * m.bonds.nz[b]};
      const std::int32_t i = m.bonds.i[b], j = m.bonds.j[b];
      nbr[fill[i]++] = {j, {d[0], d[1], d[2]}};
      nbr[fill[j]++] = {i, {-d[0], -d[1], -d[2]}};
    }
  }
  // The clouds: each neighbour's weight A_p^-1 (x_q - x_p), and the particle itself with minus
  // their sum (the gradient sees u_q - u_p), merged in id order. Each particle's fit is its own:
  // on the threads (a cloud is the particle and its neighbours, so where each starts is known);
  // a failure is reported for the lowest particle that fails, as one pass in order would.
  cloud_ptr_.assign(n + 1, 0);
  for (std::size_t p = 0; p < n; ++p)
    cloud_ptr_[p + 1] = ptr[p + 1] + static_cast<long>(p + 1);
  cloud_id_.resize(static_cast<std::size_t>(cloud_ptr_[n]));
  cloud_w_.resize(3 * static_cast<std::size_t>(cloud_ptr_[n]));
  enum Failure : int { kNone = 0, kTwice = 1, kFlat = 2 };
  std::vector<char> failure(n, kNone);
  long first_failure = static_cast<long>(n);
  const long count = static_cast<long>(n);
#pragma omp parallel for schedule(static) reduction(min : first_failure) if (count > 4096)
  for (long pl = 0; pl < count; ++pl) {
    const auto p = static_cast<std::size_t>(pl);
    const auto first = nbr.begin() + ptr[p], last = nbr.begin() + ptr[p + 1];
    std::sort(first, last, [](const Neighbour& a, const Neighbour& b) { return a.id < b.id; });
    // A tuple lists each particle once (the assembly couples every pair of it).
    for (auto q = first; q != last && !failure[p]; ++q)
      if ((q != first && q->id == (q - 1)->id) || q->id == static_cast<std::int32_t>(p))
        failure[p] = kTwice;
    double A[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, Ainv[9];
    for (auto q = first; q != last; ++q)
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          A[3 * r + c] += q->dx[r] * q->dx[c];
    if (!failure[p] && !invert_symmetric(A, Ainv)) failure[p] = kFlat;
    if (failure[p]) {
      first_failure = std::min(first_failure, pl);
      continue;
    }
    double self[3] = {0, 0, 0};
    std::size_t at = static_cast<std::size_t>(cloud_ptr_[p]), self_at = SIZE_MAX;
    const auto put_self = [&] { // its weight is filled in below
      self_at = at;
      cloud_id_[at++] = static_cast<std::int32_t>(p);
    };
    for (auto q = first; q != last; ++q) {
      if (self_at == SIZE_MAX && q->id > static_cast<std::int32_t>(p)) put_self();
      for (int r = 0; r < 3; ++r) {
        const double w =
            Ainv[3 * r] * q->dx[0] + Ainv[3 * r + 1] * q->dx[1] + Ainv[3 * r + 2] * q->dx[2];
        cloud_w_[3 * at + r] = w;
        self[r] -= w;
      }
      cloud_id_[at++] = q->id;
    }
    if (self_at == SIZE_MAX) put_self();
    for (int r = 0; r < 3; ++r)
      cloud_w_[3 * self_at + r] = self[r];
  }
  if (first_failure < count) {
    const auto p = static_cast<std::size_t>(first_failure);
    if (failure[p] == kTwice) {
      const auto first = nbr.begin() + ptr[p], last = nbr.begin() + ptr[p + 1];
      std::int32_t twice = static_cast<std::int32_t>(p);
      for (auto q = first; q != last; ++q)
        if ((q != first && q->id == (q - 1)->id) || q->id == static_cast<std::int32_t>(p)) {
          twice = q->id;
          break;
        }
      throw std::invalid_argument("bonds.law = \"dlsm\": particle " + std::to_string(p) +
                                  " is bonded twice to particle " + std::to_string(twice) +
                                  " (or to itself)");
    }
    throw std::invalid_argument(
        "bonds.law = \"dlsm\": particle " + std::to_string(p) + " has " +
        std::to_string(ptr[p + 1] - ptr[p]) +
        " bonded neighbours, not spanning three directions: its local strain (a least-squares "
        "fit over them) is undefined");
  }
  // The largest tuple, over the bonds on all threads (a maximum: the same on any number).
  int arity = 0;
  const long bonds = static_cast<long>(nb);
#pragma omp parallel reduction(max : arity) if (bonds > 32768)
  {
    std::vector<std::int32_t> ids(2 * 64);
#pragma omp for schedule(static)
    for (long k = 0; k < bonds; ++k) {
      const auto ci =
          static_cast<std::size_t>(cloud_ptr_[m.bonds.i[k] + 1] - cloud_ptr_[m.bonds.i[k]]);
      const auto cj =
          static_cast<std::size_t>(cloud_ptr_[m.bonds.j[k] + 1] - cloud_ptr_[m.bonds.j[k]]);
      if (ids.size() < ci + cj) ids.resize(ci + cj);
      arity = std::max(arity, particles(static_cast<std::size_t>(k), ids.data()));
    }
  }
  max_arity_ = arity;
}

int DlsmBonds::particles(std::size_t k, std::int32_t* ids) const {
  const std::size_t i = static_cast<std::size_t>(m_.bonds.i[k]);
  const std::size_t j = static_cast<std::size_t>(m_.bonds.j[k]);
  const std::int32_t* end =
      std::set_union(cloud_id_.data() + cloud_ptr_[i], cloud_id_.data() + cloud_ptr_[i + 1],
                     cloud_id_.data() + cloud_ptr_[j], cloud_id_.data() + cloud_ptr_[j + 1], ids);
  return static_cast<int>(end - ids);
}

// Merges i's and j's clouds into c_q = (w_iq + w_jq) / 2, the bond's gradient
// G_bond = sum_q u_q c_q^T; then u_s = l P sym(G_bond) n, P = I - n n^T, is
// sum_q (l / 2) [(c_q . n) P + (P c_q) n^T] u_q.
void DlsmBonds::bond_map(std::size_t k, BondMap& b) const {
  const std::int32_t i = m_.bonds.i[k], j = m_.bonds.j[k];
  const double n[3] = {m_.bonds.nx[k], m_.bonds.ny[k], m_.bonds.nz[k]};
  const double half_l = 0.5 * m_.bonds.length[k];
  b.ids.clear(), b.shear.clear(), b.normal.clear();
  long a = cloud_ptr_[i], ae = cloud_ptr_[i + 1], c = cloud_ptr_[j], ce = cloud_ptr_[j + 1];
  while (a < ae || c < ce) {
    const std::int32_t ia = a < ae ? cloud_id_[a] : INT32_MAX;
    const std::int32_t ic = c < ce ? cloud_id_[c] : INT32_MAX;
    const std::int32_t q = std::min(ia, ic);
    double w[3] = {0, 0, 0};
    for (int r = 0; r < 3; ++r) {
      if (ia == q) w[r] += 0.5 * cloud_w_[3 * a + r];
      if (ic == q) w[r] += 0.5 * cloud_w_[3 * c + r];
    }
    if (ia == q) ++a;
    if (ic == q) ++c;
    const double wn = w[0] * n[0] + w[1] * n[1] + w[2] * n[2];
    const double pw[3] = {w[0] - wn * n[0], w[1] - wn * n[1], w[2] - wn * n[2]};
    b.ids.push_back(q);
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s)
        b.shear.push_back(half_l * (wn * ((r == s ? 1.0 : 0.0) - n[r] * n[s]) + pw[r] * n[s]));
    const double sign = q == i ? -1.0 : q == j ? 1.0 : 0.0;
    b.normal.insert(b.normal.end(), {sign * n[0], sign * n[1], sign * n[2]});
  }
}

void DlsmBonds::tangent(std::size_t k, double* K) const {
  // One map per thread, reused: its vectors keep their capacity, so a bond allocates nothing
  // (the per-bond allocations were most of the residual check's time at 10^5 particles).
  thread_local BondMap b;
  bond_map(k, b);
  const std::size_t m = b.ids.size(), ld = 3 * m;
  const std::int32_t i = m_.bonds.i[k], j = m_.bonds.j[k];
  for (std::size_t q = 0; q < m; ++q)
    for (int s = 0; s < 3; ++s)
      for (std::size_t p = 0; p < m; ++p)
        for (int r = 0; r < 3; ++r) {
          double v = kn_ * b.normal[3 * p + r] * b.normal[3 * q + s];
          if (!pair_) {
            for (int t = 0; t < 3; ++t)
              v += ks_ * b.shear[9 * p + 3 * t + r] * b.shear[9 * q + 3 * t + s];
          } else if (b.ids[p] == i || b.ids[p] == j) {
            // Row r of particle p: +-ks (u_s)_r, whose row of B is r.
            v += (b.ids[p] == j ? ks_ : -ks_) * b.shear[9 * q + 3 * r + s];
          }
          K[(3 * q + s) * ld + 3 * p + r] = v;
        }
}

void DlsmBonds::add_internal_force(std::size_t k, const double* u, double* r) const {
  thread_local BondMap b; // as tangent's
  bond_map(k, b);
  double un = 0, us[3] = {0, 0, 0};
  for (std::size_t q = 0; q < b.ids.size(); ++q) {
    const double* uq = u + 3 * static_cast<std::size_t>(b.ids[q]);
    for (int s = 0; s < 3; ++s) {
      un += b.normal[3 * q + s] * uq[s];
      for (int t = 0; t < 3; ++t)
        us[t] += b.shear[9 * q + 3 * t + s] * uq[s];
    }
  }
  if (pair_) {
    // Eq. 28 literally: kn un n and ks us on j, their negatives on i.
    const std::int32_t i = m_.bonds.i[k], j = m_.bonds.j[k];
    const double n[3] = {m_.bonds.nx[k], m_.bonds.ny[k], m_.bonds.nz[k]};
    double* ri = r + 3 * static_cast<std::size_t>(i);
    double* rj = r + 3 * static_cast<std::size_t>(j);
    for (int s = 0; s < 3; ++s) {
      const double f = kn_ * un * n[s] + ks_ * us[s];
      rj[s] += f, ri[s] -= f;
    }
    return;
  }
  // The gradient of 1/2 kn un^2 + 1/2 ks |us|^2: kn un dun/du + ks B^T us.
  for (std::size_t q = 0; q < b.ids.size(); ++q) {
    double* rq = r + 3 * static_cast<std::size_t>(b.ids[q]);
    for (int s = 0; s < 3; ++s) {
      double f = kn_ * un * b.normal[3 * q + s];
      for (int t = 0; t < 3; ++t)
        f += ks_ * b.shear[9 * q + 3 * t + s] * us[t];
      rq[s] += f;
    }
  }
}

double DlsmBonds::energy(std::size_t k, const double* u) const {
  double us[3];
  shear_displacement(k, u, us);
  const double un = normal_displacement(k, u);
  return 0.5 * kn_ * un * un + 0.5 * ks_ * (us[0] * us[0] + us[1] * us[1] + us[2] * us[2]);
}

BondForce DlsmBonds::force(std::size_t k, const double* u) const {
  double us[3];
  shear_displacement(k, u, us);
  return {kn_ * normal_displacement(k, u),
          ks_ * std::sqrt(us[0] * us[0] + us[1] * us[1] + us[2] * us[2]), 0.0};
}

void DlsmBonds::local_strain(std::size_t p, const double* u, double eps[9]) const {
  double G[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (long e = cloud_ptr_[p]; e < cloud_ptr_[p + 1]; ++e) {
    const double* uq = u + 3 * static_cast<std::size_t>(cloud_id_[e]);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        G[3 * r + c] += uq[r] * cloud_w_[3 * e + c];
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      eps[3 * r + c] = 0.5 * (G[3 * r + c] + G[3 * c + r]);
}

void DlsmBonds::shear_displacement(std::size_t k, const double* u, double us[3]) const {
  double ei[9], ej[9];
  local_strain(static_cast<std::size_t>(m_.bonds.i[k]), u, ei);
  local_strain(static_cast<std::size_t>(m_.bonds.j[k]), u, ej);
  const double n[3] = {m_.bonds.nx[k], m_.bonds.ny[k], m_.bonds.nz[k]};
  const double l = m_.bonds.length[k];
  // Eq. 26-27: s = [eps]_bond n l, minus its part along n.
  double s[3];
  for (int r = 0; r < 3; ++r)
    s[r] = l * 0.5 *
           ((ei[3 * r] + ej[3 * r]) * n[0] + (ei[3 * r + 1] + ej[3 * r + 1]) * n[1] +
            (ei[3 * r + 2] + ej[3 * r + 2]) * n[2]);
  const double sn = s[0] * n[0] + s[1] * n[1] + s[2] * n[2];
  for (int r = 0; r < 3; ++r)
    us[r] = s[r] - sn * n[r];
}

double DlsmBonds::normal_displacement(std::size_t k, const double* u) const {
  const std::size_t i = 3 * static_cast<std::size_t>(m_.bonds.i[k]);
  const std::size_t j = 3 * static_cast<std::size_t>(m_.bonds.j[k]);
  return (u[j] - u[i]) * m_.bonds.nx[k] + (u[j + 1] - u[i + 1]) * m_.bonds.ny[k] +
         (u[j + 2] - u[i + 2]) * m_.bonds.nz[k];
}

namespace {
std::uint8_t stiff_components(const BondLawParams&) {
  return 0b111;
}
std::uint8_t floating_components(const BondLawParams&) {
  return 0;
}

// The bonded disk's sub-springs, lever arms and strengths have no meaning here: refused by key.
void check(const BondLawParams& p) {
  if (const std::string keys = bonded_disk_keys_set(p); !keys.empty())
    throw std::invalid_argument("bonds.law = \"dlsm\" has normal and multi-body shear springs, "
                                "no sub-springs or strength: leave out " +
                                keys);
}

std::unique_ptr<BondInteraction> bonds(const Model& m) {
  return std::make_unique<DlsmBonds>(m);
}
std::unique_ptr<DynamicBonds> dynamics(const Model& m) {
  return std::make_unique<DlsmDynamics>(m);
}
} // namespace

const BondLawStyle& dlsm_style() {
  static const BondLawStyle style{
      "dlsm",
      "3D points (ux, uy, uz): normal springs and the DLSM's shear springs on the local strain, "
      "energy-consistent (symmetric K) or Eq. 28 literally (bonds.dlsm_shear = \"pair\": "
      "non-symmetric K); static both, explicit the energy reading (small strain)",
      DofLayout::point3d(),
      stiff_components,
      floating_components,
      check,
      bonds,
      dynamics};
  return style;
}

} // namespace bdem
