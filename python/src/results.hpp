#pragma once
// A run's files as numpy arrays: result.h5's datasets by HDF5's C library (no h5py needed) and
// its CSV tables (history.csv, sweep.csv) as columns. These are copies out of the files.
#include <pybind11/pybind11.h>

namespace bdem::python {

void register_results(pybind11::module_& m);

} // namespace bdem::python
