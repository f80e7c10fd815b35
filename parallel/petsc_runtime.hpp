#pragma once
// PETSc's (and MPI's) start, options and ranks, for the whole program: PETSc starts on first use,
// once per process, and finishes at exit.
#include <string>
#include <vector>

#include "parallel/Exchange.hpp"

namespace bdem {

/// Hand the program's argc/argv to PETSc's initialisation (which happens on first use, so runs
/// that never touch PETSc never start MPI). PETSc reads PETSC_OPTIONS itself when it starts.
void petsc_remember_args(int argc, char** argv);
/// Initialise PETSc now if it is not yet (PetscFinalize runs at exit).
void petsc_ensure_initialized();
/// PetscOptionsInsertString on the global options: "-ksp_rtol 1e-12 -pc_type gamg".
void petsc_insert_options(const std::string& options);
/// Remove one option ("-ksp_max_it") from the global options again.
void petsc_clear_option(const std::string& name);
/// The options in PETSc's database that nothing has read ("-ksp_rtoll 1e-12"): misspelt, or
/// for a solver component that is not in use. Options PETSc reads only when it finishes
/// (-options_left, -log_view, ...) do not count. Empty when PETSc has not started.
std::vector<std::string> petsc_unused_options();

/// True on the process that writes files and prints: always when MPI is not initialised (a
/// serial run, or a run that never started PETSc), else on rank 0 of MPI_COMM_WORLD.
bool is_output_rank();
/// This process's rank in MPI_COMM_WORLD: MPI's once it is up, before that what the launcher
/// says (OMPI_COMM_WORLD_RANK, PMI_RANK, PMIX_RANK), 0 without a launcher.
int mpi_world_rank();
/// Processes this run was started on: MPI_COMM_WORLD's size once MPI is up, before that what
/// the launcher says (OMPI_COMM_WORLD_SIZE, PMI_SIZE), 1 without a launcher.
int mpi_world_size();
/// Sums (max) of n values over all ranks, in place; nothing when MPI is not running. Collective:
/// every rank must call it, with the same n.
void mpi_sum(double* values, int n);
void mpi_max(double* values, int n);
/// Under MPI with more than one rank: ends the whole job with `status` (MPI_Abort), so that a
/// failure on one rank cannot leave the others waiting in a collective call. Returns otherwise.
void mpi_abort_others(int status);
/// Every rank's `value`, in rank order (just `value` when MPI is not running).
std::vector<double> mpi_allgather(double value);
/// Every rank's `values` (any count per rank), concatenated in rank order.
std::vector<double> mpi_allgatherv(const std::vector<double>& values);
/// Every rank's `values` (the same count on every rank), concatenated in rank order.
std::vector<double> mpi_allgather(const std::vector<double>& values);

/// The model's collective steps (parallel/Exchange.hpp) over MPI_COMM_WORLD, starting MPI when a
/// launcher gave several ranks; a process on its own gets the one-rank exchange.
Exchange& mpi_exchange();

} // namespace bdem
