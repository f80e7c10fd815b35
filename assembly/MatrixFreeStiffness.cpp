#include "assembly/MatrixFreeStiffness.hpp"

#include <stdexcept>
#include <string>

#include "interactions/dlsm.hpp"
#include "interactions/law_registry.hpp"

namespace bdem {

bool matrix_free_law(const Model& m, std::string* why) {
  std::string reason;
  if (m.law.name != "dlsm")
    reason = "bonds.law = \"" + m.law.name +
             "\" is not linear in the displacements (its explicit part is incremental): only the "
             "DLSM's energy reading gives K by its action";
  else if (m.law.dlsm_shear != DlsmShear::Energy)
    reason = "the DLSM's pair reading (bonds.dlsm_shear = \"pair\") has a non-symmetric K and no "
             "dynamic part to apply it";
  else if (m.part.active() && m.part.halo_layers < dlsm_halo_layers)
    reason = "a rank's part with fewer than " + std::to_string(dlsm_halo_layers) +
             " bond layers of ghosts (the action on an owned particle reads that far)";
  if (why) *why = reason;
  return reason.empty();
}

MatrixFreeStiffness::MatrixFreeStiffness(const Model& m, const DofMap& dofs)
    : m_(m), dofs_(dofs), nc_(m.layout.components), walls_(m.walls, m.wall_contacts, m.layout) {
  std::string why;
  if (!matrix_free_law(m, &why)) throw std::invalid_argument("MatrixFreeStiffness: " + why);
  if (dofs.particles() != m.particles.size() || dofs.components() != nc_ || nc_ != 3)
    throw std::invalid_argument("MatrixFreeStiffness: the DofMap is not over the model's 3D "
                                "particles");
  bonds_ = model_bond_dynamics(m);
  for (auto& v : soa_)
    v.assign(m.particles.size(), 0.0);
  full_in_.assign(static_cast<std::size_t>(nc_) * m.particles.size(), 0.0);
  full_out_ = full_in_;
}

void MatrixFreeStiffness::apply_full(const double* u, double* r) const {
  const long n = static_cast<long>(m_.particles.size());
#pragma omp parallel for schedule(static) if (n > 4096)
  for (long p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c)
      soa_[c][p] = u[3 * p + c];
  MotionState s;
  s.n = m_.particles.size();
  s.components = 3;
  for (int c = 0; c < 3; ++c)
    s.u[c] = soa_[c].data();
  // The law is linear: its forces at u are -K_bonds u (interactions/dlsm_dynamics, tested
  // equal to minus the static interaction's action).
  bonds_->update(s, 0.0);
  std::fill(r, r + 3 * n, 0.0);
  bonds_->gather(0, s.n, r);
#pragma omp parallel for schedule(static) if (n > 4096)
  for (long i = 0; i < 3 * n; ++i)
    r[i] = -r[i];
  double K[9];
  for (std::size_t k = 0; k < walls_.size(); ++k) { // a wall spring's tangent is kn n n^T
    std::int32_t p = 0;
    walls_.particles(k, &p);
    walls_.tangent(k, K);
    const double* up = u + 3 * static_cast<long>(p);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        r[3 * static_cast<long>(p) + a] += K[b * 3 + a] * up[b];
  }
}

void MatrixFreeStiffness::apply(const double* x, double* y) const {
  const long n = static_cast<long>(m_.particles.size());
#pragma omp parallel for schedule(static) if (n > 4096)
  for (long p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      const long i = dofs_.index(static_cast<std::size_t>(p), c);
      full_in_[3 * p + c] = i >= 0 ? x[i] : 0.0;
    }
  apply_full(full_in_.data(), full_out_.data());
#pragma omp parallel for schedule(static) if (n > 4096)
  for (long p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c)
      if (const long i = dofs_.index(static_cast<std::size_t>(p), c); i >= 0)
        y[i] = full_out_[3 * p + c];
}

} // namespace bdem
