#include "interactions/model_forces.hpp"

#include "interactions/dlsm.hpp"
#include "interactions/law_registry.hpp"
#include "interactions/wall_spring.hpp"

namespace bdem {

void add_internal_forces(const Interaction& in, const double* u, double* r, std::size_t n) {
  const long tuples = static_cast<long>(in.size());
  // The DLSM's action maps each bond in a map of the thread's own (interactions/dlsm.cpp), so
  // its tuples may run on several threads at once; any other keeps its serial order (and the 2D
  // results their bits).
  if (!dynamic_cast<const DlsmBonds*>(&in) || tuples < 32768) {
    for (std::size_t k = 0; k < in.size(); ++k)
      in.add_internal_force(k, u, r);
    return;
  }
  // A fixed number of runs of consecutive tuples, each summed in order into a vector of its own
  // and the vectors then added in run order: the same sums on any number of threads.
  constexpr int runs = 4;
  std::vector<std::vector<double>> part(runs - 1, std::vector<double>(n, 0.0));
#pragma omp parallel for schedule(dynamic, 1)
  for (int t = 0; t < runs; ++t) {
    double* into = t == 0 ? r : part[t - 1].data();
    for (long k = tuples * t / runs; k < tuples * (t + 1) / runs; ++k)
      in.add_internal_force(static_cast<std::size_t>(k), u, into);
  }
  const long len = static_cast<long>(n);
#pragma omp parallel for schedule(static)
  for (long i = 0; i < len; ++i)
    for (int t = 1; t < runs; ++t)
      r[i] += part[t - 1][i];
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
  add_internal_forces(*bonds, u.data(), r.data(), r.size());
  add_internal_forces(walls, u.data(), r.data(), r.size());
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
