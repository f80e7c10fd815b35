#pragma once
// What every command shares: one error policy (exit statuses) and the optional plotting step.
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "explicit/ExplicitSolver.hpp"
#include "io/CaseFile.hpp"
#include "solvers/StaticSolve.hpp"
#include "solvers/petsc_runtime.hpp"

namespace bdem::app {

// The exception -> exit status half of `guarded`.
template <class F>
int status_of(const std::string& case_file, F&& body, bool& threw) {
  threw = true;
  try {
    const int status = body();
    threw = false;
    return status;
  } catch (const CaseError& e) {
    // Every rank reads the same case and fails alike: one says so.
    if (is_output_rank()) std::cerr << "bdem: error in case: " << e.what() << "\n";
    return 2;
  } catch (const UnstableTimeStep& e) {
    std::cerr << "bdem: error in case " << case_file << ": " << e.what() << "\n";
    return 2;
  } catch (const ModelError& e) {
    std::cerr << "bdem: cannot solve " << case_file << ": " << e.what() << "\n";
    return 3;
  } catch (const std::bad_alloc&) {
    std::cerr << "bdem: " << case_file << ": out of memory (the model outgrew this machine)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "bdem: " << e.what() << "\n";
    return 1;
  }
}

// One error policy for every command: bad input 2, unsolvable model 3, anything else 1. Under
// mpirun, a failure once MPI runs ends the whole job: the other ranks may be waiting for this
// one in a collective call and would never return.
template <class F>
int guarded(const std::string& case_file, F&& body) {
  bool threw = false;
  const int status = status_of(case_file, std::forward<F>(body), threw);
  if (threw) mpi_abort_others(status);
  return status;
}

/// Under mpirun every rank runs the command. The static solves (static, sweep, calibrate,
/// compare) run distributed; on every rank but 0 this silences stdout and the file writers, so
/// the run prints and writes once. Commands that run one process's work (explicit, crosscheck,
/// analyze) would only repeat it P times: they stop. Returns an exit status to stop with, or -1
/// to go on. Nothing happens on one process.
int mpi_gate(const std::string& command);
/// A case solved under mpirun must use the distributed backend (solver.type = "petsc").
void require_distributed_solver(const CaseConfig& c);

/// Runs a plotting script on a result (a folder or a table); plots are optional, so a failure is
/// reported, not fatal. `what` names what is complete without them.
void plot(const std::string& script, const std::string& target, const std::string& what);

} // namespace bdem::app
