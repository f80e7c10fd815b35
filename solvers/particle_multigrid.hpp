#pragma once
// The PETSc backend's default preconditioner: smoothed-aggregation multigrid whose finest level
// bdem builds itself and whose coarser levels are PETSc's GAMG.
//
// Why not GAMG on every level: on the finest level GAMG builds a filtered scalar graph of the
// matrix, its square, and a parallel maximal independent set on that square to find aggregates
// of about a particle's 2-ring; at 4e6 particles that was a fifth of its set-up. Each rank here
// grows the same kind of aggregates directly on the block graph of its own rows (Vanek, Mandel
// and Brezina 1996: a root takes its whole 2-ring if none of it is taken yet; the rest joins a
// neighbouring aggregate), in one serial pass. The prolongator is then made as GAMG makes it
// (the near-null space orthonormalised on every aggregate, one damped-Jacobi smoothing), and the
// Galerkin coarse matrix, with its own near-null space, goes to GAMG.
#include <petscksp.h>

#include <vector>

namespace bdem {

/// A near-null space of the vectors, orthonormalised (Gram-Schmidt; MatNullSpaceCreate wants
/// them so) on their communicator, leaving out those that vanish. Takes the vectors over:
/// `vecs` comes back empty.
MatNullSpace orthonormal_null_space(MPI_Comm comm, std::vector<Vec>& vecs);

/// What set_up_particle_multigrid built.
struct ParticleMultigridInfo {
  long aggregates = 0;      ///< over all ranks
  long coarse_rows = 0;     ///< rows of the coarse matrix
  long dropped_columns = 0; ///< mode columns left out: not independent on their aggregate
  double emax = 0;          ///< the estimate of the largest eigenvalue of D^-1 A
};

/// Makes the KSP's preconditioner PCMG on two levels for A (AIJ, block size = unknowns per
/// particle, the near-null space set with MatSetNearNullSpace): on A, Chebyshev (2 steps) with
/// Jacobi, the eigenvalue bounds from the estimate made for the prolongator; on P^T A P, a
/// PREONLY KSP with PCGAMG (options prefix mg_coarse_; no graph squaring, the aggregates
/// being aggressive already). Options given for those levels (-mg_levels_ksp_max_it,
/// -mg_coarse_pc_gamg_threshold, ...) apply; -bdem_esteig_ksp_max_it sets the estimate's CG
/// steps (10). Collective on A's communicator.
ParticleMultigridInfo set_up_particle_multigrid(KSP ksp, Mat A);

} // namespace bdem
