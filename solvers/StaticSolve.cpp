#include "solvers/StaticSolve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "assembly/assemble_stiffness.hpp"
#include "solvers/diagnose_mechanism.hpp"

namespace bdem {
namespace {
double norm(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x * x;
  return std::sqrt(s);
}
} // namespace

bool rotations_have_stiffness(const BondLawParams& law) {
  return law.ks != 0 || law.dwr != 0;
}

StaticResult solve_static(const Model& model, const DofMap& dofs, LinearSolver& solver) {
  StaticResult r;
  const auto t0 = std::chrono::steady_clock::now();
  StiffnessAssembler assembler(model, dofs);
  assembler.assemble();
  const SymmetricMatrix& K = assembler.matrix();
  const std::vector<double> f = assembler.wall_load();
  r.assemble_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.unknowns = K.n;
  if (norm(f) == 0)
    throw ModelError("nothing loads the model: every prescribed wall displacement is zero");
  // A sweep over values (stiffness, wall load) keeps the pattern: one analysis serves it all.
  r.analysis_reused = solver.analysed_for(K);
  try {
    if (!r.analysis_reused) solver.analyse(K);
    solver.factor(K);
  } catch (const SingularSystem& e) {
    const Mechanism m = diagnose_mechanism(K, solver);
    if (m.found) throw ModelError("the model has a mechanism: " + m.describe());
    throw ModelError(std::string("the stiffness matrix cannot be factored: ") + e.what());
  }
  if (solver.suspect_singular()) {
    const Mechanism m = diagnose_mechanism(K, solver);
    if (m.found) throw ModelError("the model has a mechanism: " + m.describe());
    solver.factor(K); // ill-conditioned but not singular: the shifted factor is not the answer
  }
  const std::vector<double> x = solver.solve(f);
  r.stats = solver.stats();
  if (r.analysis_reused) r.stats.analyse_seconds = 0;
  const auto Kx = K.multiply(x);
  double res = 0;
  for (long k = 0; k < K.n; ++k)
    res += (Kx[k] - f[k]) * (Kx[k] - f[k]);
  r.residual = std::sqrt(res) / norm(f);
  for (double v : x)
    if (!std::isfinite(v)) throw ModelError("the solve produced non-finite displacements");
  r.u = dofs.expand(x);
  // Independent check from the bond law itself: net force on every unknown should vanish.
  const auto net = residual_forces(model, r.u);
  double fmax = 0, netmax = 0;
  for (double v : f)
    fmax = std::max(fmax, std::abs(v));
  for (std::size_t p = 0; p < dofs.particles(); ++p)
    for (int c = 0; c < 3; ++c)
      if (dofs.active(p, c)) netmax = std::max(netmax, std::abs(net[3 * p + c]));
  r.force_residual = fmax > 0 ? netmax / fmax : 0;
  r.reactions = wall_reactions(model.walls, model.wall_contacts, r.u);
  return r;
}

} // namespace bdem
