#pragma once
// What every command shares: one error policy (exit statuses) and the optional plotting step.
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "explicit/ExplicitSolver.hpp"
#include "io/CaseFile.hpp"
#include "parallel/petsc_runtime.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem::app {

/// Writes "bdem: [rank R] <text>" (the prefix only under mpirun with several ranks) to stderr in
/// one write, flushed: under mpirun the job may end right after (mpi_abort_others), and lines
/// of different ranks must not interleave.
void report_error(const std::string& text);

// The exception -> exit status half of `guarded`. Every rank that fails says why: an error may
// be seen on one rank only (its part of the model, a file only it opens), and the job ends
// with the first rank's abort.
template <class F>
int status_of(const std::string& case_file, F&& body, bool& threw) {
  threw = true;
  try {
    const int status = body();
    threw = false;
    return status;
  } catch (const CaseError& e) {
    report_error(std::string("error in case: ") + e.what());
    return 2;
  } catch (const UnstableTimeStep& e) {
    report_error("error in case " + case_file + ": " + e.what());
    return 2;
  } catch (const SolverOptionError& e) {
    report_error(std::string("bad solver option: ") + e.what());
    return 2;
  } catch (const ModelError& e) {
    report_error("cannot solve " + case_file + ": " + e.what());
    return 3;
  } catch (const SolveFailed& e) {
    report_error("cannot solve " + case_file + ": " + e.what());
    return 3;
  } catch (const std::bad_alloc&) {
    std::cerr << "bdem: " << case_file << ": out of memory (the model outgrew this machine)\n";
    return 1;
  } catch (const std::exception& e) {
    report_error(e.what());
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
/// A case solved under mpirun must use the distributed backend (solver.type = "petsc", or
/// "auto", which takes it there).
void require_distributed_solver(const CaseConfig& c);

/// The registered loading tests, each with the commands that run it, and the packings (for
/// `bdem --help`).
std::string styles_help();

/// Runs a plotting script on a result (a folder or a table); plots are optional, so a failure is
/// reported, not fatal. `what` names what is complete without them.
void plot(const std::string& script, const std::string& target, const std::string& what);

} // namespace bdem::app
