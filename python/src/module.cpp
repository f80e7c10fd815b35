// bdem._bdem: the extension half of `import bdem` (the package's __init__.py is the other).
#include <pybind11/pybind11.h>

#include "case.hpp"
#include "commands.hpp"
#include "errors.hpp"
#include "linalg/blas_threads.hpp"
#include "packing.hpp"
#include "parallel/petsc_runtime.hpp"
#include "results.hpp"

namespace {
// PETSc starts on first use (a case with solver.type = "petsc") with these arguments and
// PETSC_OPTIONS, and finishes at exit (parallel/petsc_runtime.cpp), as in the CLI.
char program_name[] = "bdem";
char* program_argv[] = {program_name, nullptr};
} // namespace

PYBIND11_MODULE(_bdem, m) {
  m.doc() = "bdem's solver from Python (the extension; use the package `bdem`).";
  bdem::petsc_remember_args(1, program_argv);
  bdem::blas_serial_by_default();
  bdem::python::register_errors(m);
  bdem::python::register_case(m);
  bdem::python::register_commands(m);
  bdem::python::register_results(m);
  bdem::python::register_packing(m);
}
