#pragma once
// PETSc's Krylov solvers behind LinearSolver: by default conjugate gradients preconditioned by
// smoothed-aggregation multigrid over the near-null space the caller hands in, its finest level
// bdem's (the PC type bdempmg, particle_multigrid.hpp) and the rest PCGAMG (-bdem_pc_type gamg:
// GAMG on every level). Every PETSc option passes through, under the prefix bdem_ or without it
// (petsc_options.hpp). solver.ordering does not apply: PETSc orders (or does not) as its options
// say.
#include <memory>
#include <string>
#include <vector>

#include "parallel/petsc_runtime.hpp"
#include "solvers/LinearSolver.hpp"

namespace bdem {

/// The PETSc matrix is MATAIJ on PETSC_COMM_WORLD (MPIAIJ under mpirun -n P) with the blocks'
/// size, each rank owning a contiguous range of whole blocks. factor_blocks() (what solve_static
/// uses) has every rank fill only its own rows from the caller's block rows, numbered as its
/// BlockDistribution says: a whole problem (held by every rank) in the caller's order, split in
/// runs; a rank's part after the lower ranks' owned blocks, its ghosts' blocks found through a
/// PETSc AO. analyse()/factor() take an assembled SymmetricMatrix (held whole by every rank) in
/// its own order, with the layout set_unknown_layout() gave, for the mechanism diagnosis, the FEM
/// reference and tests. solve() takes and returns vectors in the unknowns: whole ones on every
/// rank, or a part's own (owned and ghost blocks; only the owned rows of the load are read).
class PetscSolver final : public LinearSolver {
public:
  PetscSolver();
  ~PetscSolver() override;
  PetscSolver(const PetscSolver&) = delete;
  PetscSolver& operator=(const PetscSolver&) = delete;

  std::string name() const override { return "petsc"; }
  void set_unknown_layout(UnknownLayout layout) override { layout_ = std::move(layout); }
  void analyse(const SymmetricMatrix& A) override;
  void factor(const SymmetricMatrix& A, double shift = 0.0) override;
  std::vector<double> solve(const std::vector<double>& b) override;
  bool builds_from_blocks() const override { return true; }
  bool factor_blocks(BlockSystem system) override;
  /// CG (the KSP the options say) on a PETSc shell matrix that applies A, on one process, the
  /// preconditioner (bdempmg, or what -bdem_pc_type names) set up on the matrix filled from the
  /// rows of `preconditioner` (petsc_operator.cpp).
  bool takes_operator() const override { return true; }
  void factor_operator(const LinearOperator& A, BlockSystem preconditioner) override;
  /// The KSP's preconditioner type, set up on the stand-in alone (symmetric positive definite),
  /// applied; on one process (petsc_operator.cpp).
  std::vector<double> precondition(const std::vector<double>& r) override;

  struct System; ///< the PETSc objects and the numbering (petsc_system.hpp)

private:
  /// factor_blocks: the structure (numbering, preallocation, near-null space, KSP) for the
  /// system, and then its values.
  void build_structure(const BlockSystem& system);
  void fill_values(const BlockRowSource& rows);
  void note_multigrid();
  /// After the set-up of factor_blocks' matrix: throws SingularSystem, with the blocks, when K
  /// has a null space (a mechanism), on any number of ranks.
  void check_for_mechanism();
  std::unique_ptr<System> sys_;
  UnknownLayout layout_;
};

} // namespace bdem
