#include "interactions/model_forces.hpp"

#include "interactions/law_registry.hpp"
#include "interactions/wall_spring.hpp"

namespace bdem {

void add_internal_forces(const Interaction& in, const double* u, double* r) {
  for (std::size_t k = 0; k < in.size(); ++k)
    in.add_internal_force(k, u, r);
}

std::vector<BondForce> bond_forces(const Model& m, const std::vector<double>& u) {
  const auto bonds = model_bonds(m);
  std::vector<BondForce> f(bonds->size());
  for (std::size_t b = 0; b < f.size(); ++b)
    f[b] = bonds->force(b, u.data());
  return f;
}

std::vector<double> residual_forces(const Model& m, const std::vector<double>& u) {
  const auto bonds = model_bonds(m);
  const DofLayout& layout = bonds->layout();
  const WallSprings walls(m.walls, m.wall_contacts, layout);
  std::vector<double> r(u.size(), 0.0);
  add_internal_forces(*bonds, u.data(), r.data());
  add_internal_forces(walls, u.data(), r.data());
  for (double& v : r)
    v = -v;
  if (m.gravity != 0) {
    const std::size_t nc = static_cast<std::size_t>(layout.components);
    const std::size_t y = static_cast<std::size_t>(layout.translation(1));
    for (std::size_t p = 0; p < m.particles.size(); ++p)
      r[nc * p + y] -= m.particles.mass[p] * m.gravity;
  }
  return r;
}

} // namespace bdem
