#include "statics/nonsymmetric_solve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "assembly/assemble_general.hpp"
#include "assembly/assemble_stiffness.hpp"
#include "interactions/model_forces.hpp"
#include "interactions/wall_spring.hpp"
#include "solvers/CholmodSolver.hpp"
#include "solvers/diagnose_mechanism.hpp"
#include "statics/nonsymmetric_stability.hpp"
#include "statics/solve_checks.hpp"
#include "statics/solver_input.hpp"

namespace bdem {

namespace {

// A singular non-symmetric K, located: the DLSM's two readings of Eq. 28 have the same
// zero-energy motions (those that leave every bond's u_n and u_s zero: unpinned rigid motions,
// loose particles), and the energy reading's symmetric K is what the mechanism diagnosis takes.
std::string locate_singularity(const Model& model, const DofMap& dofs, const char* what) {
  Model energy = model;
  energy.law.dlsm_shear = DlsmShear::Energy;
  StiffnessAssembler a(energy, dofs);
  a.assemble();
  CholmodSolver cholesky("amd");
  cholesky.analyse(a.matrix());
  const Mechanism mech = diagnose_mechanism(a.matrix(), cholesky);
  if (mech.found)
    return "the model has a mechanism: " + describe_mechanism(mech.nodes) +
           " (found on the energy reading's K, whose zero-energy motions are the pair reading's)";
  return std::string("the non-symmetric stiffness cannot be factored: ") + what;
}
} // namespace

StaticResult solve_static_nonsymmetric(const Model& model, const DofMap& dofs,
                                       UmfpackSolver& solver) {
  if (model.part.active())
    throw ModelError("the non-symmetric static solve takes the whole model: run on one process");
  StaticResult r;
  r.solver = "umfpack";
  r.unknowns = dofs.size();
  const auto t0 = std::chrono::steady_clock::now();
  const SparseMatrix K = assemble_general(model, dofs);
  r.assemble_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::vector<double> f = wall_load(model, dofs);
  if (norm(f) == 0)
    throw ModelError("nothing loads the model: every prescribed wall displacement is zero and "
                     "there is no gravity");
  try {
    solver.factor(K);
  } catch (const SingularSystem& e) {
    throw ModelError(locate_singularity(model, dofs, e.what()));
  }
  // An equilibrium that grows without load is no answer (the pair reading with ks < 0).
  const NonsymmetricStability stability = nonsymmetric_stability(K, dofs, solver);
  if (stability.unstable())
    throw ModelError(describe_nonsymmetric_instability(model, dofs, stability));
  r.stability = stability.describe();
  const std::vector<double> x = solver.solve(f);
  r.stats = solver.stats();
  const std::vector<double> Kx = K.multiply(x);
  double e2 = 0;
  for (long k = 0; k < K.n; ++k)
    e2 += (Kx[k] - f[k]) * (Kx[k] - f[k]);
  r.residual = std::sqrt(e2) / norm(f);
  r.u = dofs.expand(x);
  // The independent check: the net force from each interaction's action at u.
  const auto net = residual_forces(model, r.u);
  double most_f = 0, most_net = 0;
  for (double v : f)
    most_f = std::max(most_f, std::abs(v));
  const int nc = dofs.components();
  for (std::size_t p = 0; p < model.particles.size(); ++p)
    for (int c = 0; c < nc; ++c)
      if (dofs.active(p, c)) most_net = std::max(most_net, std::abs(net[nc * p + c]));
  r.force_residual = most_net / most_f;
  if (!(r.force_residual <= 1e-8))
    throw ModelError("the non-symmetric solve's answer leaves a net force of " +
                     std::to_string(r.force_residual) +
                     " of the largest load on a free DOF (the interactions' action disagrees "
                     "with the assembled K)");
  r.reactions = wall_reactions(model.walls, model.wall_contacts, r.u, model.layout);
  return r;
}

} // namespace bdem
