#pragma once
// What bdem.case_from_arrays asks of the extension: the pairs of disks from numpy that overlap,
// found as Eq. 12 finds bonds (model/Bonds.cpp's cell grid), so that the check is O(n).
#include <pybind11/pybind11.h>

namespace bdem::python {

void register_packing(pybind11::module_& m);

} // namespace bdem::python
