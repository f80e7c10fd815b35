// The central-force lattice (bonds.law = "central"): each bond a normal spring kn between two
// points, which carry translations only (2D: ux, uy). No shear, no bending, no rotations: the
// bonded-disk law with ks = 0 and dWR = 0 on the same bonds, whose rotations carry no stiffness
// and are eliminated, is the same model. Its affine (hyper-elastic) theory is the paper's at
// ks = 0: nu = 1/3 on the triangle lattice.
//
// In an explicit run (CentralDynamics) each bond's normal force grows every step by kn (vj -
// vi) . m dt, m the bond's unit normal at mid-step (exact for a rigid rotation, as the
// bonded-disk law's increments), and acts along the normal at the step's end; bonds do not
// break.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "interactions/law_registry.hpp"
#include "interactions/pair_bonds.hpp"
#include "parallel/ThreadPartials.hpp"

namespace bdem {
namespace {

// The energy kn e^2 / 2 = f^2 / (2 kn) a spring carrying f holds.
double spring_energy(double kn, double f) {
  return kn > 0 ? 0.5 * f * f / kn : 0.0;
}

class CentralBonds : public PairBonds {
public:
  explicit CentralBonds(const Model& m) : PairBonds(m, DofLayout::point2d()), kn_(m.law.kn) {}

  std::string style() const override { return "central"; }
  // [A -A; -A A] with A = kn n n^T, on (ux_i, uy_i, ux_j, uy_j).
  void tangent(std::size_t k, double* K) const override {
    const double nx = m_.bonds.nx[k], ny = m_.bonds.ny[k];
    const double a[2][2] = {{kn_ * nx * nx, kn_ * nx * ny}, {kn_ * nx * ny, kn_ * ny * ny}};
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        K[c * 4 + r] = (r < 2) == (c < 2) ? a[r % 2][c % 2] : -a[r % 2][c % 2];
  }
  void add_internal_force(std::size_t k, const double* u, double* r) const override {
    const double f = force(k, u).normal;
    const std::size_t i = 2 * static_cast<std::size_t>(m_.bonds.i[k]);
    const std::size_t j = 2 * static_cast<std::size_t>(m_.bonds.j[k]);
    const double fx = f * m_.bonds.nx[k], fy = f * m_.bonds.ny[k]; // against j's DOFs
    r[i] -= fx, r[i + 1] -= fy;
    r[j] += fx, r[j + 1] += fy;
  }
  double energy(std::size_t k, const double* u) const override {
    return spring_energy(kn_, force(k, u).normal);
  }
  // Tension positive: kn times the extension (uj - ui) . n.
  BondForce force(std::size_t k, const double* u) const override {
    const std::size_t i = 2 * static_cast<std::size_t>(m_.bonds.i[k]);
    const std::size_t j = 2 * static_cast<std::size_t>(m_.bonds.j[k]);
    const double extension =
        (u[j] - u[i]) * m_.bonds.nx[k] + (u[j + 1] - u[i + 1]) * m_.bonds.ny[k];
    return {kn_ * extension, 0.0, 0.0};
  }

private:
  double kn_;
};

class CentralDynamics final : public DynamicBonds {
public:
  explicit CentralDynamics(const Model& m)
      : n_(m.particles.size()), m_(m.bonds.size()), kn_(m.law.kn), bi_(m.bonds.i), bj_(m.bonds.j),
        fn_(m_, 0.0), nodal_(m_, Nodal{0, 0}), broken_(m_, BondBreak::none), inc_(bi_, bj_, n_) {
    if (m.law.breakable())
      throw std::invalid_argument("bonds.law = \"central\" has no strength: its bonds do not "
                                  "break (leave out bonds.tensile_strength and bonds.cohesion)");
  }

  std::string style() const override { return "central"; }

  double update(const MotionState& s, double dt) override {
    const double *x0 = s.x0[0], *y0 = s.x0[1], *ux = s.u[0], *uy = s.u[1];
    const double *vx = s.v[0], *vy = s.v[1];
    const int threads = omp_get_max_threads();
    ThreadPartials part(threads);
#pragma omp parallel if (m_ > 8192)
    {
      const int t = omp_get_thread_num();
      double sum = 0, energy = 0;
#pragma omp for schedule(static)
      for (long b = 0; b < static_cast<long>(m_); ++b) {
        const int i = bi_[b], j = bj_[b];
        energy += spring_energy(kn_, fn_[b]);
        const double dx = (x0[j] + ux[j]) - (x0[i] + ux[i]);
        const double dy = (y0[j] + uy[j]) - (y0[i] + uy[i]);
        const double qx = vx[j] - vx[i], qy = vy[j] - vy[i];
        const double mx = dx - 0.5 * dt * qx, my = dy - 0.5 * dt * qy;
        const double lm = std::sqrt(mx * mx + my * my), l = std::sqrt(dx * dx + dy * dy);
        // The extension rate along the mid-step normal, and the force along the normal at n+1
        // on i (tension pulls it towards j): the bonded-disk law's normal spring, operation for
        // operation.
        const double rate = qx * (mx / lm) + qy * (my / lm);
        fn_[b] += kn_ * (rate * dt);
        nodal_[b] = Nodal{fn_[b] * (dx / l), fn_[b] * (dy / l)};
        sum += std::abs(fn_[b]);
      }
      part.sum[t] = sum;
      part.sum2[t] = energy;
    }
    mean_force_ = m_ ? part.total() / static_cast<double>(m_) : 0.0;
    return part.total2();
  }

  /// (fx, fy) per particle.
  void gather(std::size_t p0, std::size_t p1, double* f) const override {
    for (std::size_t p = p0; p < p1; ++p, f += 2)
      for (long e = inc_.ptr[p]; e < inc_.ptr[p + 1]; ++e) {
        const std::uint32_t entry = inc_.entry[e];
        const Nodal& g = nodal_[BondIncidence::bond(entry)];
        const double sign = BondIncidence::is_j(entry) ? -1.0 : 1.0;
        f[0] += sign * g.fx;
        f[1] += sign * g.fy;
      }
  }

  void save(SavedState& out) const override {
    out.put("bonds/normal", fn_);
    std::vector<double> nodal;
    for (const Nodal& g : nodal_)
      nodal.insert(nodal.end(), {g.fx, g.fy});
    out.put("bonds/nodal", nodal);
  }
  void restore(const SavedState& in) override {
    in.take("bonds/normal", fn_, m_);
    std::vector<double> nodal;
    in.take("bonds/nodal", nodal, 2 * m_);
    for (std::size_t b = 0; b < m_; ++b)
      nodal_[b] = {nodal[2 * b], nodal[2 * b + 1]};
    // The mean force travels with the run's energy books ('run/energies', slot 3: see
    // ExplicitSolver::save); the solver checks the array's length.
    const std::vector<double>& books = in.reals("run/energies");
    if (books.size() > 3) mean_force_ = books[3];
  }

  void start_from(const MotionState& s, const std::vector<BondForce>& F) override {
    if (F.size() != m_) throw std::invalid_argument("start_from: expected a force per bond");
    const double *x0 = s.x0[0], *y0 = s.x0[1], *ux = s.u[0], *uy = s.u[1];
    for (std::size_t b = 0; b < m_; ++b) {
      const int i = bi_[b], j = bj_[b];
      const double dx = (x0[j] + ux[j]) - (x0[i] + ux[i]);
      const double dy = (y0[j] + uy[j]) - (y0[i] + uy[i]);
      const double l = std::sqrt(dx * dx + dy * dy);
      fn_[b] = F[b].normal;
      nodal_[b] = Nodal{fn_[b] * (dx / l), fn_[b] * (dy / l)};
    }
  }
  std::vector<BondForce> forces() const override {
    std::vector<BondForce> f(m_);
    for (std::size_t b = 0; b < m_; ++b)
      f[b] = {fn_[b], 0.0, 0.0};
    return f;
  }
  const std::vector<BondBreak>& broken() const override {
    return broken_;
  }
  std::size_t broken_count() const override {
    return 0;
  }
  std::size_t newly_broken() const override {
    return 0;
  }
  double breakage_energy() const override {
    return 0;
  }
  double mean_force() const override {
    return mean_force_;
  }
  bool joins(std::int32_t a, std::int32_t b) const override {
    return inc_.joins(a, b, bi_, bj_, broken_);
  }

private:
  struct Nodal {
    double fx, fy; // on i; j gets -fx, -fy
  };
  std::size_t n_, m_;
  double kn_;
  std::vector<std::int32_t> bi_, bj_;
  std::vector<double> fn_; // normal force, tension positive
  std::vector<Nodal> nodal_;
  std::vector<BondBreak> broken_; // none, always
  BondIncidence inc_;             // each particle's bonds
  double mean_force_ = 0;
};

std::uint8_t stiff_components(const BondLawParams&) {
  return 0b11;
}
std::uint8_t floating_components(const BondLawParams&) {
  return 0;
}

// The bonded disk's keys have no meaning here: refused, not ignored.
void check(const BondLawParams& p) {
  std::string keys = p.ks != 0 ? "bonds.ks_ratio" : "";
  if (const std::string more = bonded_disk_keys_set(p); !more.empty())
    keys += (keys.empty() ? "" : ", ") + more;
  if (!keys.empty())
    throw std::invalid_argument("bonds.law = \"central\" has normal springs only, no shear, "
                                "bending or strength: leave out " +
                                keys);
}

std::unique_ptr<BondInteraction> bonds(const Model& m) {
  return std::make_unique<CentralBonds>(m);
}
std::unique_ptr<DynamicBonds> dynamics(const Model& m) {
  return std::make_unique<CentralDynamics>(m);
}

} // namespace

const BondLawStyle& central_style() {
  static const BondLawStyle style{"central",
                                  "normal springs only, on ux, uy: no rotations",
                                  DofLayout::point2d(),
                                  stiff_components,
                                  floating_components,
                                  check,
                                  bonds,
                                  dynamics};
  return style;
}

} // namespace bdem
