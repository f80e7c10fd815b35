#include "statics/StaticSolve.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "assembly/assemble_stiffness.hpp"
#include "interactions/law_registry.hpp"
#include "interactions/model_forces.hpp"
#include "interactions/wall_spring.hpp"
#include "parallel/petsc_runtime.hpp"
#include "solvers/diagnose_mechanism.hpp"
#include "statics/instability.hpp"
#include "statics/solve_checks.hpp"
#include "statics/solver_input.hpp"

namespace bdem {
DofMap model_unknowns(const Model& m) {
  return DofMap(m.particles.size(), m.layout, bond_law_style(m.law.name).stiff_components(m.law));
}

void pin_floating(const Model& m, DofMap& dofs, int particle) {
  const std::uint8_t floating = bond_law_style(m.law.name).floating_components(m.law);
  for (int c = 0; c < 8; ++c)
    if (floating >> c & 1u) dofs.pin(particle, c);
}

namespace {
// After diagnose_mechanism the solver holds a factor of the scaled matrix Ks + sigma I
// (Ks = S K S). Iterative refinement with it converges to the solution of Ks y = S f that has no
// component along the null space: every deforming mode's error shrinks by sigma/(lambda + sigma)
// per pass, and the null components stay at round-off because S f is orthogonal to them (the
// load does no work on a mechanism). The mode the diagnosis found is projected out at the end to
// remove that round-off too.
std::vector<double> solve_orthogonal_to_mechanisms(const SymmetricMatrix& K,
                                                   const std::vector<double>& f,
                                                   LinearSolver& solver, const Mechanism& m) {
  const auto d = K.diagonal();
  std::vector<double> s(K.n), b(K.n), y(K.n, 0.0), x(K.n);
  for (long k = 0; k < K.n; ++k) {
    s[k] = 1 / std::sqrt(d[k]);
    b[k] = s[k] * f[k];
  }
  const double nb = norm(b);
  std::vector<double> r = b;
  for (int it = 0; it < 60 && norm(r) > 1e-13 * nb; ++it) {
    const auto dy = solver.solve(r);
    for (long k = 0; k < K.n; ++k)
      y[k] += dy[k], x[k] = s[k] * y[k];
    const auto Kx = K.multiply(x);
    for (long k = 0; k < K.n; ++k)
      r[k] = b[k] - s[k] * Kx[k];
  }
  if (!(norm(r) <= 1e-10 * nb))
    throw ModelError("the model has a mechanism and soft modes too close to it to separate "
                     "them (bonds.floppy = \"remove\" drops the particles instead): " +
                     describe_mechanism(m.nodes));
  if (static_cast<long>(m.mode.size()) == K.n) {
    double c = 0;
    for (long k = 0; k < K.n; ++k)
      c += y[k] * m.mode[k];
    for (long k = 0; k < K.n; ++k)
      y[k] -= c * m.mode[k];
  }
  for (long k = 0; k < K.n; ++k)
    x[k] = s[k] * y[k];
  return x;
}
} // namespace

StaticResult solve_static(const Model& model, const DofMap& dofs, LinearSolver& solver,
                          const StaticOptions& options) {
  StaticResult r;
  r.unknowns = dofs.size();
  if (model.part.active()) {
    // A rank's part: the unknowns of its owned particles (first in the part) add up to the whole.
    double n = static_cast<double>(dofs.first(model.owned()));
    mpi_sum(&n, 1);
    r.unknowns = static_cast<long>(n);
    if (!solver.builds_from_blocks() || options.zero_mechanisms)
      throw ModelError("a distributed model is solved by the PETSc backend's own assembly only "
                       "(bonds.floppy = \"zero\" needs the whole matrix): run on one process");
  }
  // A backend that builds its own (distributed) operator from the block rows: no SymmetricMatrix
  // at all. Should it meet a mechanism, the assembled path below diagnoses it.
  bool flagged = false;
  if (solver.builds_from_blocks() && !options.zero_mechanisms) {
    const std::vector<double> f = static_load(model, dofs);
    try {
      r.analysis_reused = solver.factor_blocks(block_system(model, dofs));
      const std::vector<double> x = solver.solve(f);
      r.stats = solver.stats();
      if (r.analysis_reused) r.stats.analyse_seconds = 0;
      r.assemble_seconds = r.stats.assemble_seconds;
      r.residual = r.stats.residual; // ||b - K x|| / ||b|| on the backend's own matrix
      finish_static(model, dofs, f, x, r);
      return r;
    } catch (const SingularSystem& e) {
      // The backend found the blocks on its own (distributed) operator: they are the particles,
      // named by their ids in the whole model (block_system).
      // A 3D law with a negative shear spring (the DLSM's ks < 0) may instead be unstable: the
      // backend's check finds a vector of no or negative energy and cannot tell which.
      if (!e.blocks.empty() && model.layout.dim == 3 && model.law.ks < 0)
        throw ModelError("the model has a mechanism or an unstable mode (K is singular or not "
                         "positive definite): " +
                         describe_mechanism(e.blocks) +
                         "; solver.type = \"cholmod\" locates an unstable mode");
      if (!e.blocks.empty())
        throw ModelError("the model has a mechanism: " + describe_mechanism(e.blocks));
      // A failed preconditioner or a breakdown, with no particles named: the assembled
      // diagnosis below needs the whole matrix, which no rank of a distributed run holds.
      if (model.part.active())
        throw ModelError(std::string("the model cannot be solved (") + e.what() +
                         "); no mechanism was found on the distributed matrix");
      flagged = true;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  StiffnessAssembler assembler(model, dofs);
  assembler.assemble();
  const SymmetricMatrix& K = assembler.matrix();
  const std::vector<double> f = static_load(model, dofs);
  r.assemble_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // A sweep over values (stiffness, wall load) keeps the pattern: one analysis serves it all.
  r.analysis_reused = solver.analysed_for(K);
  Mechanism mech;
  try {
    if (!r.analysis_reused) {
      solver.set_unknown_layout(unknown_layout(model, dofs));
      solver.analyse(K);
    }
    // An iterative backend that flagged the system need not fail on it again (CG converges on
    // many singular systems): diagnose first.
    if (flagged) mech = diagnose_mechanism(K, solver);
    if (!mech.found) solver.factor(K);
  } catch (const SingularSystem& e) {
    mech = diagnose_mechanism(K, solver);
    if (mech.indefinite) throw ModelError(describe_instability(model, dofs, K, mech, solver));
    if (!mech.found)
      throw ModelError(std::string("the stiffness matrix cannot be factored: ") + e.what());
  }
  if (!mech.found && !mech.indefinite && solver.suspect_singular()) {
    mech = diagnose_mechanism(K, solver);
    // Ill-conditioned but not singular: the shifted factor the diagnosis left is not the answer.
    if (!mech.found && !mech.indefinite) solver.factor(K);
  }
  // Not even semi-definite (a flagged iterative solve's diagnosis, or a suspect factor's).
  if (mech.indefinite) throw ModelError(describe_instability(model, dofs, K, mech, solver));
  // The matrix's nodes are the particles.
  if (mech.found && !options.zero_mechanisms)
    throw ModelError("the model has a mechanism: " + describe_mechanism(mech.nodes));
  if (mech.found && mech.mode.empty()) // a DOF without any stiffness: nothing holds it at all
    throw ModelError("the model has a mechanism that no bond touches: " +
                     describe_mechanism(mech.nodes));
  const std::vector<double> x =
      mech.found ? solve_orthogonal_to_mechanisms(K, f, solver, mech) : solver.solve(f);
  r.mechanism_particles = mech.found ? mech.nodes.size() : 0;
  r.stats = solver.stats();
  if (r.analysis_reused) r.stats.analyse_seconds = 0;
  const auto Kx = K.multiply(x);
  double res = 0;
  for (long k = 0; k < K.n; ++k)
    res += (Kx[k] - f[k]) * (Kx[k] - f[k]);
  r.residual = std::sqrt(res) / norm(f);
  finish_static(model, dofs, f, x, r);
  return r;
}

} // namespace bdem
