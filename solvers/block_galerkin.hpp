#pragma once
// The particle multigrid's smoothed prolongator and Galerkin coarse matrix on one process, made
// on the OpenMP threads from the aggregates themselves.
//
// Why not PETSc's MatMatMult and MatPtAP: Debian's PETSc 3.18 forms them on one thread, with a
// general symbolic phase that discovers the coarse pattern row by row. On the paper's
// 200,000-particle DLSM block they were two thirds of the preconditioner's set-up (A P0 0.5 s,
// P^T A P 2.1 s of 3.6 s). Here the patterns follow from the aggregates: block row k of
// P = (I - omega D^-1 A) P0 has the aggregates of k's neighbours (S_k), block row k of A P those
// of their neighbours (T_k), and coarse block row a gathers the T_k of every k whose S_k holds a.
// Every entry is summed by one thread in a fixed order (neighbours, then blocks, ascending), so
// the bits do not depend on the number of threads.
#include <petscmat.h>

#include <vector>

namespace bdem {

/// What smoothed_galerkin() makes; the caller destroys both.
struct SmoothedGalerkin {
  Mat P = nullptr;  ///< (I - omega D^-1 A) P0, rows as A's, nm columns per aggregate
  Mat Ac = nullptr; ///< P^T A P
};

/// For a MATSEQAIJ matrix A whose rows come in blocks of `bs` (block k: rows bs k .. bs k + bs-1),
/// aggregate `agg[k]` in [0, count) of every block, and the tentative prolongator P0 whose row r
/// holds q[r nm + m] in column nm agg[r / bs] + m (m < nm): P and P^T A P, with
/// D^-1 = `dinv` (one value a row). Any pattern of A within its blocks' rows is accepted.
SmoothedGalerkin smoothed_galerkin(Mat A, int bs, int nm, const std::vector<PetscInt>& agg,
                                   PetscInt count, const std::vector<PetscScalar>& q,
                                   const PetscScalar* dinv, double omega);

} // namespace bdem
