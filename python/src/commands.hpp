#pragma once
// The commands of the CLI (app/commands_*.cpp) from Python, through the same drivers: each takes
// a checked case, runs without the GIL and returns the run's summary (the summary.json it wrote)
// as a dict; the package's Python half (bdem/__init__.py) wraps it with the run's arrays.
#include <pybind11/pybind11.h>

namespace bdem::python {

void register_commands(pybind11::module_& m);

} // namespace bdem::python
