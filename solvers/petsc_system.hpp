#pragma once
// PetscSolver's PETSc objects and the numbering between the caller's unknowns and PETSc's rows,
// shared by the backend's files: the matrix from block rows (petsc_block_matrix.cpp) or from an
// assembled SymmetricMatrix (petsc_assembled_matrix.cpp), the mechanism check
// (petsc_mechanism_probe.cpp) and the solve (PetscSolver.cpp).
//
// PETSc sees a matrix of bs unknowns on every block: the unknowns a block lacks (pinned DOFs) are
// padded with decoupled identity rows, so that the block size, which the multigrid uses to
// aggregate whole blocks, stays that of the blocks. The padding carries a zero load and comes out
// zero; it never changes the answer.
#include <petscksp.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "linalg/NoInitVector.hpp"
#include "solvers/PetscSolver.hpp"

namespace bdem {

inline std::string count_of(std::size_t n, const char* what) {
  return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct PetscSolver::System {
  Mat M = nullptr;
  /// factor_operator: the shell that applies the caller's operator (M is then the
  /// preconditioner's matrix only); null otherwise.
  Mat A = nullptr;
  const LinearOperator* op = nullptr;
  std::vector<double> op_x, op_y; ///< the operator's vectors, in the caller's unknowns
  KSP ksp = nullptr;
  /// precondition() under -bdem_pc_use_amat 1: the KSP's preconditioner type set up on (M, M),
  /// the stand-in alone (the KSP's own then smooths with the operator on the finest level,
  /// which an eigensolver looking for a negative mode must not), made on first use.
  PC stand_in_pc = nullptr;
  Vec x = nullptr, b = nullptr, r = nullptr;
  Vec x_all = nullptr;         ///< the whole solution, on every rank (a whole problem on P ranks)
  VecScatter to_all = nullptr; ///< x -> x_all
  Vec x_ghost = nullptr;       ///< a part's ghost values (a distributed problem)
  VecScatter to_ghosts = nullptr;
  std::vector<PetscInt> ghost_blocks; ///< PETSc block of each ghost, in local order
  bool part = false;                  ///< built for a rank's part of a distributed problem
  PetscInt global_blocks = 0;         ///< blocks over all ranks
  std::vector<PetscInt> source;       ///< a part's unknown -> x's local array, or the ghosts'
  PetscInt row0 = 0, row1 = 0;        ///< PETSc rows this rank owns: whole blocks
  int bs = 1;
  long n = 0;                  ///< real unknowns
  std::vector<PetscInt> pad;   ///< real unknown -> PETSc row
  std::vector<PetscInt> extra; ///< PETSc rows that are padding
  double padding_diagonal = 1;
  // factor_blocks(): this rank's block rows (the local block of each, in row order), every local
  // block's PETSc block, and the key the structure was built for.
  std::vector<std::int32_t> mine;
  std::vector<PetscInt> pos;
  bool from_blocks = false;
  std::uint64_t structure_key = 0;
  std::vector<long> block_id;   ///< factor_blocks: each owned block's name (BlockDistribution)
  bool options_checked = false; ///< the unused-option check ran (after the first solve)
  /// factor_operator: M's MatMult on the OpenMP threads (solvers/petsc_threaded_mult), set
  /// again after each assembly; -bdem_threaded_mult 0 keeps PETSc's.
  bool threaded_mult = false;
  /// factor_operator on one process: M is a sequential AIJ matrix on arrays of its own (csr_*),
  /// its structure written at once and its values filled in place on the threads, rather than
  /// inserted row by row (-bdem_stand_in_csr 0 inserts them; so does a -bdem_mat_type).
  /// want_csr asks the next build_structure for it.
  bool want_csr = false, own_csr = false;
  std::vector<PetscInt> csr_i;
  NoInitVector<PetscInt> csr_j;        ///< written whole by create_csr_matrix's threads
  NoInitVector<PetscScalar> csr_a;     ///< written whole by fill_values' threads
  std::vector<std::uint8_t> csr_order; ///< per block row: its blocks' rank in column order
  std::vector<long> csr_block_start;   ///< per block row: its first value in csr_a

  ~System() { release(); }
  void release();
  /// The operator the KSP solves with: the shell, or M.
  Mat op_mat() const { return A ? A : M; }
  bool owns(PetscInt row) const { return row >= row0 && row < row1; }
  /// Whole blocks per rank: rank r of P owns block rows [blocks r / P, blocks (r + 1) / P).
  void split_rows(long blocks);
  /// The matrix, exactly preallocated from block counts per owned block row: full rows for AIJ
  /// and BAIJ (d: block columns this rank owns too, o: the others), the upper triangle's for
  /// -bdem_mat_type sbaij.
  void create_matrix(PetscInt N, const std::vector<PetscInt>& full_d,
                     const std::vector<PetscInt>& full_o, const std::vector<PetscInt>& upper_d,
                     const std::vector<PetscInt>& upper_o);
  /// The multigrid builds its coarse spaces from the near-null space; `local` holds this rank's
  /// rows of each vector.
  void set_near_null_space(const std::vector<std::vector<double>>& local);
  /// Vectors, the gather of the solution, and the KSP (configure_solver). Returns its label.
  std::string create_solver();
  /// After the values are in: padding rows get `padding_diagonal` (typical of the real diagonal,
  /// which keeps them inside the spectrum), then assembly and the preconditioner's set-up.
  void set_up(double shift);
};

} // namespace bdem
