#pragma once
// bdem.Case: a checked case (CaseConfig) loaded from a file, built from a dict, or changed by
// overrides; every key goes through the one table of io/CaseKeys.cpp and its messages.
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace bdem::python {

void register_case(pybind11::module_& m);

/// `set=` of the Python API: None, a dict {"bonds.ks_ratio": 0.2} (values as TOML values) or a
/// list of "key=value" strings, as `--set` takes them.
std::vector<std::string> overrides_of(const pybind11::handle& set);

/// A Python value (bool, int, float, str, or a list of them) as TOML value text.
std::string toml_value(const pybind11::handle& v);

} // namespace bdem::python
