#pragma once
// bdem's C++ exceptions as Python exceptions of named classes, with the messages the command line
// prints for them (app/command_support.hpp, status_of): bdem.CaseError for a bad case or option,
// bdem.SolveError for a model that cannot be solved, bdem.UnstableTimeStep, bdem.CheckpointError,
// all deriving bdem.Error.
#include <pybind11/pybind11.h>

#include <exception>
#include <string>

namespace bdem::python {

void register_errors(pybind11::module_& m);

/// Raises the Python exception for the C++ exception `e` (the one being handled) of work on
/// `where` (the case file, or the checkpoint a resume reads). Needs the GIL.
[[noreturn]] void raise_translated(const std::string& where, std::exception_ptr e);

/// Runs body() without the GIL (the solves are long, and no Python object is touched in them)
/// and turns what it throws into bdem's Python exceptions; a Python exception raised in a
/// callback it made (a progress hook, Ctrl-C) goes through as it is.
template <class F>
auto released(const std::string& where, F&& body) -> decltype(body()) {
  try {
    pybind11::gil_scoped_release nogil;
    return body();
  } catch (const pybind11::error_already_set&) {
    throw;
  } catch (...) {
    // `nogil` is gone: the GIL is held again here.
    raise_translated(where, std::current_exception());
  }
}

/// The same with the GIL held (for quick work that builds Python objects).
template <class F>
auto translated(const std::string& where, F&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const pybind11::error_already_set&) {
    throw;
  } catch (const pybind11::builtin_exception&) {
    throw;
  } catch (...) {
    raise_translated(where, std::current_exception());
  }
}

} // namespace bdem::python
