#pragma once
// PETSc's Krylov solvers behind LinearSolver: by default conjugate gradients preconditioned by
// smoothed-aggregation multigrid that knows the rigid-body modes of the particles, its finest
// level built by bdem from the particle graph and the rest by PCGAMG (particle_multigrid.hpp;
// -pc_type gamg for GAMG on every level); every PETSc option (-ksp_type, -pc_type,
// -pc_factor_mat_solver_type, ...) passes through. solver.ordering does not apply: PETSc orders
// (or does not) as its options say.
#include <memory>
#include <string>
#include <vector>

#include "solvers/LinearSolver.hpp"
#include "parallel/petsc_runtime.hpp"

namespace bdem {

/// Rigid-body motions of the particle system in its unknowns: x-translation, y-translation and
/// the rotation about the centroid (ux, uy, theta) = (-(y - yc), x - xc, 1). A node's unknowns are
/// read as (ux, uy, theta) when it has three, (ux, uy) when no node has three (rotations
/// eliminated); a node with fewer unknowns had DOFs pinned and is read as the trailing components
/// (the UCS and punch tests pin ux, then theta), which is a guess that only affects the hint.
std::vector<std::vector<double>> rigid_body_modes(const SymmetricMatrix& A);

/// The PETSc matrix is MATAIJ on PETSC_COMM_WORLD (MPIAIJ under mpirun -n P) with the particles'
/// block size, each rank owning a contiguous range of whole particle blocks. factor_model() (what
/// solve_static uses) has every rank compute only its own rows from the bond law: of a whole model
/// (held by every rank) the blocks are numbered along a Hilbert curve and split in runs; of a
/// rank's part (cut_part, lattice_part) the rank owns its owned particles' blocks and finds its
/// ghosts' through a PETSc AO. analyse()/factor() take an assembled SymmetricMatrix (held whole by
/// every rank) in the model's order, for the mechanism diagnosis and for tests. solve() takes and
/// returns vectors in the model's unknowns: whole ones on every rank, or a part's own (owned and
/// ghost particles; only the owned rows of the load are read).
class PetscSolver final : public LinearSolver {
public:
  PetscSolver();
  ~PetscSolver() override;
  PetscSolver(const PetscSolver&) = delete;
  PetscSolver& operator=(const PetscSolver&) = delete;

  std::string name() const override { return "petsc"; }
  void analyse(const SymmetricMatrix& A) override;
  void factor(const SymmetricMatrix& A, double shift = 0.0) override;
  std::vector<double> solve(const std::vector<double>& b) override;
  bool builds_from_model() const override { return true; }
  bool factor_model(const Model& model, const DofMap& dofs) override;

private:
  void note_multigrid();
  /// After the set-up of a model's matrix: throws SingularSystem, with the particles, when K has
  /// a null space (a mechanism), on any number of ranks.
  void check_for_mechanism();
  void refuse_unused_options();
  struct Impl;
  struct Probe;
  std::unique_ptr<Impl> impl_;
};

} // namespace bdem
