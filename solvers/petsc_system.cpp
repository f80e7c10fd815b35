#include "solvers/petsc_system.hpp"

#include <algorithm>

#include "parallel/petsc_check.hpp"
#include "solvers/particle_multigrid.hpp"
#include "solvers/petsc_options.hpp"
#include "solvers/petsc_threaded_mult.hpp"

namespace bdem {

void PetscSolver::System::release() {
  if (petsc_alive()) { // else PETSc finished first (at exit): its memory went with it
    if (ksp) KSPDestroy(&ksp);
    if (stand_in_pc) PCDestroy(&stand_in_pc);
    if (M) MatDestroy(&M);
    if (A) MatDestroy(&A);
    if (x) VecDestroy(&x);
    if (b) VecDestroy(&b);
    if (r) VecDestroy(&r);
    if (to_all) VecScatterDestroy(&to_all);
    if (x_all) VecDestroy(&x_all);
    if (to_ghosts) VecScatterDestroy(&to_ghosts);
    if (x_ghost) VecDestroy(&x_ghost);
  }
  ksp = nullptr, stand_in_pc = nullptr, M = nullptr, A = nullptr;
  x = b = r = x_all = x_ghost = nullptr;
  own_csr = false; // M, which used them, is gone
  csr_i.clear(), csr_j.clear(), csr_a.clear(), csr_order.clear(), csr_block_start.clear();
  csr_i.shrink_to_fit(), csr_j.shrink_to_fit(), csr_a.shrink_to_fit();
  to_all = to_ghosts = nullptr;
  op = nullptr;
  threaded_mult = false;
  part = false;
  from_blocks = false;
}

void PetscSolver::System::split_rows(long blocks) {
  PetscMPIInt rank = 0, size = 1;
  petsc_check(MPI_Comm_rank(PETSC_COMM_WORLD, &rank), "MPI_Comm_rank");
  petsc_check(MPI_Comm_size(PETSC_COMM_WORLD, &size), "MPI_Comm_size");
  row0 = static_cast<PetscInt>(bs * (blocks * rank / size));
  row1 = static_cast<PetscInt>(bs * (blocks * (rank + 1) / size));
}

void PetscSolver::System::create_matrix(PetscInt N, const std::vector<PetscInt>& full_d,
                                        const std::vector<PetscInt>& full_o,
                                        const std::vector<PetscInt>& upper_d,
                                        const std::vector<PetscInt>& upper_o) {
  const PetscInt local = row1 - row0;
  petsc_check(MatCreate(PETSC_COMM_WORLD, &M), "MatCreate");
  petsc_check(MatSetOptionsPrefix(M, kSolverPrefix), "MatSetOptionsPrefix");
  petsc_check(MatSetSizes(M, local, local, N, N), "MatSetSizes");
  petsc_check(MatSetBlockSize(M, bs), "MatSetBlockSize");
  // AIJ with the block size: PETSc 3.18's GAMG builds its graph only from AIJ ("No method
  // creategraph for Mat of type seqbaij"), and reads the block size from it. -bdem_mat_type
  // baij|sbaij still applies, for preconditioners that prefer blocks. MATAIJ is SEQAIJ on one
  // rank, MPIAIJ on several.
  petsc_check(MatSetType(M, MATAIJ), "MatSetType");
  petsc_check(MatSetFromOptions(M), "MatSetFromOptions");
  petsc_check(
      MatXAIJSetPreallocation(M, bs, full_d.data(), full_o.data(), upper_d.data(), upper_o.data()),
      "preallocation");
  petsc_check(MatSetOption(M, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE), "MatSetOption");
  petsc_check(MatSetOption(M, MAT_NO_OFF_PROC_ENTRIES, PETSC_TRUE), "MatSetOption");
  PetscBool sbaij = PETSC_FALSE;
  petsc_check(PetscObjectTypeCompareAny(reinterpret_cast<PetscObject>(M), &sbaij, MATSEQSBAIJ,
                                        MATSBAIJ, MATMPISBAIJ, ""),
              "MatGetType");
  if (sbaij) petsc_check(MatSetOption(M, MAT_IGNORE_LOWER_TRIANGULAR, PETSC_TRUE), "MatSetOption");
  petsc_check(MatSetOption(M, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption");
  petsc_check(MatSetOption(M, MAT_SYMMETRY_ETERNAL, PETSC_TRUE), "MatSetOption");
}

void PetscSolver::System::set_near_null_space(const std::vector<std::vector<double>>& local) {
  std::vector<Vec> vecs;
  for (const auto& m : local) {
    Vec v = nullptr;
    petsc_check(VecCreateMPI(PETSC_COMM_WORLD, row1 - row0, PETSC_DETERMINE, &v), "VecCreateMPI");
    PetscScalar* a = nullptr;
    petsc_check(VecGetArray(v, &a), "VecGetArray");
    std::copy(m.begin(), m.end(), a);
    petsc_check(VecRestoreArray(v, &a), "VecRestoreArray");
    vecs.push_back(v);
  }
  MatNullSpace nsp = orthonormal_null_space(PETSC_COMM_WORLD, vecs);
  petsc_check(MatSetNearNullSpace(M, nsp), "MatSetNearNullSpace");
  petsc_check(MatNullSpaceDestroy(&nsp), "MatNullSpaceDestroy");
}

std::string PetscSolver::System::create_solver() {
  petsc_check(MatCreateVecs(M, &x, &b), "MatCreateVecs");
  petsc_check(VecDuplicate(b, &r), "VecDuplicate");
  PetscMPIInt size = 1;
  petsc_check(MPI_Comm_size(PETSC_COMM_WORLD, &size), "MPI_Comm_size");
  if (part) { // a part needs its ghosts' values only
    IS from = nullptr;
    petsc_check(ISCreateBlock(PETSC_COMM_SELF, bs, static_cast<PetscInt>(ghost_blocks.size()),
                              ghost_blocks.data(), PETSC_COPY_VALUES, &from),
                "ISCreateBlock");
    petsc_check(
        VecCreateSeq(PETSC_COMM_SELF, bs * static_cast<PetscInt>(ghost_blocks.size()), &x_ghost),
        "VecCreateSeq");
    petsc_check(VecScatterCreate(x, from, x_ghost, nullptr, &to_ghosts), "VecScatterCreate");
    petsc_check(ISDestroy(&from), "ISDestroy");
  } else if (size > 1) { // one rank holds the whole solution in x already
    petsc_check(VecScatterCreateToAll(x, &to_all, &x_all), "VecScatterCreateToAll");
  }
  petsc_check(KSPCreate(PETSC_COMM_WORLD, &ksp), "KSPCreate");
  return configure_solver(ksp);
}

void PetscSolver::System::set_up(double shift) {
  for (PetscInt e : extra)
    petsc_check(MatSetValue(M, e, e, padding_diagonal + shift, ADD_VALUES), "MatSetValue");
  petsc_check(MatAssemblyBegin(M, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  petsc_check(MatAssemblyEnd(M, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  if (threaded_mult) use_threaded_mult(M);
  // The preconditioner is set up again for the new values (the particle multigrid builds its
  // levels afresh).
  petsc_check(KSPSetOperators(ksp, op_mat(), M), "KSPSetOperators");
  petsc_check(KSPSetUp(ksp), "KSPSetUp");
  PC pc = nullptr;
  petsc_check(KSPGetPC(ksp, &pc), "KSPGetPC");
  // A set-up can fail on some ranks only (a zero pivot in one rank's block); every rank must
  // take the same branch, or the collective fallback that follows would hang. PETSc 3.18 has
  // no PCReduceFailedReason, so the reasons are reduced here: any failure wins.
  PCFailedReason local = PC_NOERROR;
  petsc_check(PCGetFailedReasonRank(pc, &local), "PCGetFailedReasonRank");
  int mine[2] = {static_cast<int>(local), -static_cast<int>(local)}, all[2] = {0, 0};
  MPI_Allreduce(mine, all, 2, MPI_INT, MPI_MAX, PetscObjectComm(reinterpret_cast<PetscObject>(pc)));
  const PCFailedReason why = static_cast<PCFailedReason>(all[0] != PC_NOERROR ? all[0] : -all[1]);
  if (why != PC_NOERROR)
    throw SingularSystem(std::string("PETSc preconditioner set-up failed: ") + PCFailedReasons[why],
                         -1);
}

} // namespace bdem
