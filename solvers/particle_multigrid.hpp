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

#include <string>
#include <vector>

namespace bdem {

/// A near-null space of the vectors, orthonormalised (Gram-Schmidt; MatNullSpaceCreate wants
/// them so) on their communicator, leaving out those that vanish. Takes the vectors over:
/// `vecs` comes back empty.
MatNullSpace orthonormal_null_space(MPI_Comm comm, std::vector<Vec>& vecs);

/// What the multigrid built for its matrix.
struct ParticleMultigridInfo {
  long aggregates = 0;      ///< over all ranks
  long coarse_rows = 0;     ///< rows of the coarse matrix
  long dropped_columns = 0; ///< mode columns left out: not independent on their aggregate
  double emax = 0;          ///< the estimate of the largest eigenvalue of D^-1 A
};

/// The PC type (PCRegister): PCMG on two levels for its matrix A (AIJ, block size = unknowns per
/// block, the near-null space set with MatSetNearNullSpace), built again at every set-up. On A,
/// Chebyshev (2 steps) with Jacobi, the eigenvalue bounds from the estimate made for the
/// prolongator; on P^T A P, a PREONLY KSP with PCGAMG (prefix mg_coarse_; no graph squaring, the
/// aggregates being aggressive already). The levels take their options as PCMG's do
/// (<prefix>mg_levels_ksp_max_it, <prefix>mg_coarse_pc_gamg_threshold, ...); the estimate's CG
/// (10 steps) is under <prefix>esteig_. Set the PC's prefix before its type. -ksp_view shows
/// what it built.
inline constexpr const char* PCBDEMPMG = "bdempmg";

/// PCRegister(PCBDEMPMG, ...), once per process; PETSc must be running.
void register_particle_multigrid();

/// What a PC of type PCBDEMPMG built at its last set-up; false for any other PC, or before one.
bool particle_multigrid_info(PC pc, ParticleMultigridInfo& info);

/// The hierarchy the PC is made of, for A as above (collective on A's communicator): the
/// smoothed prolongator P and the Galerkin coarse matrix P^T A P with its own near-null space;
/// the caller destroys both.
struct ParticleHierarchy {
  Mat P = nullptr, Ac = nullptr;
  ParticleMultigridInfo info;
};
ParticleHierarchy particle_hierarchy(Mat A, const std::string& esteig_prefix);

} // namespace bdem
