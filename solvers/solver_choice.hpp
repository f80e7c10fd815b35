#pragma once
// solver.type = "auto": which backend solves a symmetric static system, CHOLMOD's supernodal
// Cholesky or PETSc's CG with the particle multigrid, from numbers alone (the unknowns, CHOLMOD's
// predicted factor from its symbolic analysis, the memory, how many solves share the pattern).
// Its callers gather the numbers and say what the PETSc path cannot take; the constants are
// measurements (docs/performance.md, "Choosing the solver").
#include <string>

namespace bdem {

struct SolverChoiceInput {
  double unknowns = 0;
  int dim = 2; ///< 2 or 3: the PETSc path's cost per unknown differs (3D: the DLSM's rows)
  /// CHOLMOD's symbolic analysis (cholmod_l_analyze): the factor's entries and the flops of one
  /// numeric factorisation; negative while not analysed.
  double factor_nnz = -1, factor_flops = -1;
  double memory_bytes = 0;  ///< memory available now (0: unknown, not weighed)
  long solves = 1;          ///< solves that will share the sparsity pattern (a sweep's points)
  bool distributed = false; ///< under mpirun with more than one rank (CHOLMOD is one process)
  /// Why the PETSc path cannot take the case (a non-symmetric law, bonds.floppy = "zero", ...);
  /// empty when it can.
  std::string petsc_refusal;
};

/// The measured costs the choice weighs.
struct SolverCostModel {
  /// Below this many unknowns CHOLMOD is chosen without an analysis (its factor is cheap there
  /// and the analysis is its own first step anyway), in 2D and in 3D. 2D: 1e5 particles with
  /// rotations, where CHOLMOD took 2.1 s on a random packing (3e5 unknowns) against PETSc's 5.9 s
  /// (the lattice without rotations, 2e5 unknowns: 1.3-2.4 s against 2.8-3.3 s).
  /// 3D: the DLSM's block of 640 particles (1,917 unknowns), where both took 0.9 s.
  double direct_below_unknowns_2d = 3e5, direct_below_unknowns_3d = 3e3;
  /// From this many unknowns on, a single solve goes to PETSc without an analysis (the
  /// analysis and the assembly it needs would only delay the PETSc solve); a sweep of many
  /// solves analyses anyway, as the analysis is then a small part of the run. 2D: 4e5
  /// particles with rotations (6e5 without), past the measured crossings (about even at 3e5
  /// particles on the lattice without rotations, 6e5 unknowns, and on a random packing, 9e5).
  /// 3D: the bounds meet and nothing is analysed, sweeps included: assembling the DLSM's K
  /// (hundreds of entries a row) alone takes longer than PETSc's matrix-free solve (2,016
  /// particles: 2.6 s against 3.6 s in all; 4,608: 6.4 s against 5.0 s, CHOLMOD 19 s).
  double iterative_from_unknowns_2d = 1.2e6, iterative_from_unknowns_3d = 3e3;
  /// CHOLMOD's time for one factorisation and solve: flops / rate + entries * per_entry
  /// (measured from 1e5 to 1e6 particles, lattice and random: 3-6 GFLOP/s in the fastest of
  /// each size's rounds on the loaded 2-core machine, its BLAS on one thread below 1e11 flops;
  /// the solve about 5e-9 s an entry).
  double cholmod_flop_rate = 4e9, cholmod_seconds_per_entry = 5e-9;
  /// PETSc's time for one set-up, mechanism check and solve, per unknown, on the same loaded
  /// machine (2D: 1.2-1.5e-5 on the lattice at 2e5 and 6e5 unknowns, 0.6-1.3e-5 at 2e6; 2-2.2e-5
  /// on random packings at 3e5 and 9e5).
  /// 3D, matrix-free with PETSc's start-up: 3e-4 to 6e-4 from 6e3 to 2.6e4 unknowns.
  double petsc_seconds_per_unknown_2d = 1.5e-5, petsc_seconds_per_unknown_3d = 3e-4;
  /// CHOLMOD's factor in memory: bytes per entry (supernodal L with its indices), and the part
  /// of the available memory it may take.
  double factor_bytes_per_entry = 16, factor_memory_fraction = 0.5;
};

struct SolverChoice {
  /// "cholmod" or "petsc"; empty when the choice needs CHOLMOD's analysis first
  /// (choose_solver again with factor_nnz and factor_flops).
  std::string chosen;
  std::string why; ///< the numbers that decided, for summary.json
  /// The predicted seconds of all the solves by each (negative where not predicted).
  double cholmod_seconds = -1, petsc_seconds = -1;
};

SolverChoice choose_solver(const SolverChoiceInput& in, const SolverCostModel& model = {});

/// True when choose_solver would take CHOLMOD by size alone (no analysis needed): what the
/// memory estimate before building a model assumes.
bool direct_by_size(double unknowns, int dim, const SolverCostModel& model = {});

} // namespace bdem
