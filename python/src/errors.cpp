#include "errors.hpp"

#include <new>

#include "explicit/ExplicitSolver.hpp"
#include "io/CaseFile.hpp"
#include "model/SavedState.hpp"
#include "solvers/LinearSolver.hpp"
#include "statics/StaticSolve.hpp"

namespace py = pybind11;

namespace bdem::python {
namespace {

// The classes, made once at import; the module holds references to them as attributes too.
PyObject* error_class = nullptr;
PyObject* case_error_class = nullptr;
PyObject* solver_option_error_class = nullptr;
PyObject* solve_error_class = nullptr;
PyObject* unstable_class = nullptr;
PyObject* checkpoint_error_class = nullptr;

PyObject* make_class(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string qualified = std::string("bdem.") + name;
  PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (!cls) throw py::error_already_set();
  m.add_object(name, py::handle(cls));
  return cls;
}

[[noreturn]] void raise(PyObject* cls, const std::string& message) {
  PyErr_SetString(cls, message.c_str());
  throw py::error_already_set();
}

} // namespace

void register_errors(py::module_& m) {
  error_class = make_class(m, "Error", PyExc_RuntimeError, "Every error bdem raises.");
  case_error_class = make_class(m, "CaseError", error_class,
                                "A bad case: the message names the file (or the override), the "
                                "key and what is wrong (the CLI's exit status 2).");
  solver_option_error_class = make_class(
      m, "SolverOptionError", case_error_class,
      "A solver option the backend cannot take or never used (a misspelt PETSc option).");
  solve_error_class = make_class(m, "SolveError", error_class,
                                 "A model that cannot be solved: a mechanism (the message names "
                                 "the particles) or an iterative solve short of its tolerance "
                                 "(the CLI's exit status 3).");
  unstable_class = make_class(m, "UnstableTimeStep", error_class,
                              "An explicit time step the model cannot take stably.");
  checkpoint_error_class =
      make_class(m, "CheckpointError", error_class,
                 "A checkpoint that is missing, damaged, edited or inconsistent.");
}

void raise_translated(const std::string& where, std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const CaseError& x) {
    raise(case_error_class, std::string("error in case: ") + x.what());
  } catch (const UnstableTimeStep& x) {
    raise(unstable_class, "error in case " + where + ": " + x.what());
  } catch (const SolverOptionError& x) {
    raise(solver_option_error_class, std::string("bad solver option: ") + x.what());
  } catch (const ModelError& x) {
    raise(solve_error_class, "cannot solve " + where + ": " + x.what());
  } catch (const SolveFailed& x) {
    raise(solve_error_class, "cannot solve " + where + ": " + x.what());
  } catch (const CheckpointError& x) {
    raise(checkpoint_error_class, "cannot resume from " + where + ": " + x.what());
  } catch (const std::bad_alloc&) {
    raise(PyExc_MemoryError, where + ": out of memory (the model outgrew this machine)");
  } catch (const std::exception& x) {
    raise(error_class, x.what());
  } catch (...) {
    raise(error_class, where + ": an error that is no std::exception");
  }
}

} // namespace bdem::python
