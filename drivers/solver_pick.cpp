#include "drivers/solver_pick.hpp"

#include <omp.h>

#include <chrono>

#include "assembly/MatrixFreeStiffness.hpp"
#include "assembly/assemble_stiffness.hpp"
#include "drivers/build_model.hpp"
#include "interactions/law_registry.hpp"
#include "parallel/petsc_runtime.hpp"

namespace bdem {

std::string petsc_refusal(const CaseConfig& c, const Model& m) {
  if (!bond_law_style(m.law.name).bonds(m)->symmetric())
    return "bonds.dlsm_shear = \"" + c.bonds.dlsm_shear +
           "\" gives a non-symmetric stiffness (UMFPACK's LU solves it; CG takes symmetric "
           "systems only)";
  if (c.bonds.floppy == "zero")
    return "bonds.floppy = \"zero\" refines the answer with a factor of the assembled K";
  return "";
}

std::string solver_type_without_model(const CaseConfig& c) {
  if (c.solver.type != "auto") return c.solver.type;
  return mpi_world_size() > 1 ? "petsc" : "cholmod";
}

SolverPick pick_solver(const CaseConfig& c, const Model& m, const DofMap& dofs, long solves) {
  const auto t0 = std::chrono::steady_clock::now();
  SolverPick p;
  p.solver = c.solver;
  SolverChoiceInput in;
  in.unknowns = static_cast<double>(dofs.size());
  in.dim = m.layout.dim;
  in.solves = solves;
  in.distributed = mpi_world_size() > 1;
  in.petsc_refusal = petsc_refusal(c, m);
  // 3D: PETSc's way is the matrix-free operator, measured on the UCS's blocks; its assembled
  // path on the DLSM's K (GAMG, 47 iterations against the matrix-free 17 on 40 x 42 x 8,
  // docs/dlsm.md) and the 3D punch (dlsm_punch: 674 s matrix-free against 10.6 s by CHOLMOD,
  // one run each beside other work) are not measured faster than CHOLMOD, which takes them.
  const bool matrix_free = c.bonds.floppy == "error" && matrix_free_law(m);
  if (in.petsc_refusal.empty() && m.layout.dim == 3 && !in.distributed) {
    if (!matrix_free)
      in.petsc_refusal = "in 3D only the matrix-free operator is measured faster than CHOLMOD, "
                         "and it cannot take this case";
    else if (c.test.type != "ucs")
      in.petsc_refusal = "in 3D the matrix-free operator is measured faster than CHOLMOD on "
                         "the UCS only, and this is test.type = \"" +
                         c.test.type + "\"";
  }
  in.memory_bytes = machine_memory_bytes();
  // The operator is chosen with the solver: one named alone is refused as it always was.
  if (c.solver.operator_ == "matrix-free")
    throw CaseError(c.file + ": solver.operator = \"matrix-free\" needs solver.type = \"petsc\" " +
                    "(with solver.type = \"auto\" the operator is chosen with the solver)");
  p.choice = choose_solver(in);
  if (p.choice.chosen.empty()) { // the size leaves it open: CHOLMOD's analysis of K decides
    StiffnessAssembler assembler(m, dofs);
    assembler.assemble();
    auto cholmod = make_solver({"cholmod", c.solver.ordering});
    cholmod->analyse(assembler.matrix());
    in.factor_nnz = cholmod->stats().factor_nnz;
    in.factor_flops = cholmod->stats().factor_flops;
    p.choice = choose_solver(in);
    if (p.choice.chosen == "cholmod") p.analysed = std::move(cholmod);
  }
  p.solver.type = p.choice.chosen;
  // The DLSM's energy reading takes the matrix-free operator where its law allows it (a
  // mechanism's diagnosis needs the assembled K, so bonds.floppy = "error" only).
  if (p.solver.type == "petsc" && m.layout.dim == 3 && matrix_free)
    p.solver.operator_ = "matrix-free";
  const bool big_factor = in.factor_flops >= 1e11; // CholmodSolver's BlasThreads
  p.threads = p.solver.type == "petsc" || big_factor ? omp_get_max_threads() : 1;
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

nlohmann::json describe_pick(const SolverPick& p) {
  nlohmann::json j = {{"chosen", p.choice.chosen}, {"why", p.choice.why}, {"threads", p.threads}};
  if (p.solver.operator_ == "matrix-free") j["operator"] = "matrix-free";
  if (p.choice.cholmod_seconds >= 0)
    j["predicted_seconds"] = {{"cholmod", p.choice.cholmod_seconds},
                              {"petsc", p.choice.petsc_seconds}};
  j["seconds"] = p.seconds;
  return j;
}

} // namespace bdem
