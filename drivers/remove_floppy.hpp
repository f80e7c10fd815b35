#pragma once
// bonds.floppy = "remove" for any static test (Test: apply(Model&), dofs(const Model&)): factor
// the stiffness; while it has a mechanism, drop the particles the diagnosis finds moving in it (a
// generic start vector picks up the whole null space at once, so one or two rounds usually do),
// re-form the bonds of the rest and set the test's walls and pins on them again.
//
// The rounds factor the whole matrix with CHOLMOD whatever backend solves the final model: the
// diagnosis needs a factor that flags a singular matrix (an iterative backend converges on a
// consistent singular system and flags nothing, so its rounds removed no disk and the solve
// after them met the same mechanism).
#include "assembly/DofMap.hpp"
#include "assembly/assemble_stiffness.hpp"
#include "drivers/build_model.hpp"
#include "io/CaseFile.hpp"
#include "model/Model.hpp"
#include "solvers/LinearSolver.hpp"
#include "solvers/diagnose_mechanism.hpp"
#include "statics/solver_input.hpp"

namespace bdem {

template <class Test>
void remove_floppy(const CaseConfig& c, Model& m, const Test& test, DofMap& dofs) {
  auto solver = make_solver({"cholmod", c.solver.ordering});
  for (int round = 0; round < 100; ++round) {
    StiffnessAssembler a(m, dofs);
    a.assemble();
    const SymmetricMatrix& K = a.matrix();
    Mechanism mech;
    try {
      solver->analyse(K);
      solver->factor(K);
      if (!solver->suspect_singular()) return;
      mech = diagnose_mechanism(K, *solver);
    } catch (const SingularSystem&) {
      mech = diagnose_mechanism(K, *solver);
    }
    if (!mech.found) return;
    if (mech.nodes.size() + 2 > m.particles.size())
      throw ModelError("bonds.floppy = \"remove\": every particle is floppy at this dGap (" +
                       describe_mechanism(mech.nodes) + ")");
    m.floppy_removed += mech.nodes.size(); // the stiffness matrix's nodes are the particles
    remove_particles(c, m, mech.nodes);
    test.apply(m);
    dofs = test.dofs(m);
  }
  throw ModelError("bonds.floppy = \"remove\": mechanisms remain after 100 rounds of removal");
}

} // namespace bdem
