#include "model/Model.hpp"

namespace bdem {

std::vector<BondForce> bond_forces(const Model& m, const std::vector<double>& u) {
  const BondLaw law(m.law);
  std::vector<BondForce> f(m.bonds.size());
  for (std::size_t b = 0; b < m.bonds.size(); ++b) {
    const BondFrame fr = m.frame(b);
    f[b] = law.force(fr, BondLaw::strain(fr, &u[3 * m.bonds.i[b]], &u[3 * m.bonds.j[b]]));
  }
  return f;
}

std::vector<double> residual_forces(const Model& m, const std::vector<double>& u) {
  std::vector<double> r(u.size(), 0.0);
  const BondLaw law(m.law);
  for (std::size_t b = 0; b < m.bonds.size(); ++b) {
    const BondFrame fr = m.frame(b);
    const int i = m.bonds.i[b], j = m.bonds.j[b];
    const BondForce F = law.force(fr, BondLaw::strain(fr, &u[3 * i], &u[3 * j]));
    double gi[3], gj[3];
    BondLaw::internal_forces(fr, F, gi, gj);
    for (int c = 0; c < 3; ++c) {
      r[3 * i + c] -= gi[c];
      r[3 * j + c] -= gj[c];
    }
  }
  if (m.gravity != 0)
    for (std::size_t p = 0; p < m.particles.size(); ++p)
      r[3 * p + 1] -= m.particles.mass[p] * m.gravity;
  for (const auto& c : m.wall_contacts) {
    const Wall& w = m.walls[c.wall];
    const double comp = w.nx * (w.ux - u[3 * c.particle]) + w.ny * (w.uy - u[3 * c.particle + 1]);
    r[3 * c.particle] += w.kn * comp * w.nx;
    r[3 * c.particle + 1] += w.kn * comp * w.ny;
  }
  return r;
}

} // namespace bdem
