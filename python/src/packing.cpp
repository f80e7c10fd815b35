#include "packing.hpp"

#include <pybind11/numpy.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "model/Bonds.hpp"
#include "model/Particles.hpp"

namespace py = pybind11;

namespace bdem::python {
namespace {

using Column = py::array_t<double, py::array::c_style | py::array::forcecast>;

// (i, j, overlap) of every pair of disks that overlap by more than `tolerance` times the smaller
// radius (i < j, ascending); a pair sharing its centre has overlap inf. The caller has checked
// that the arrays are finite, of one length, and the radii > 0.
py::list overlapping_pairs(const Column& x, const Column& y, const Column& r, double tolerance) {
  Particles p;
  const auto n = static_cast<std::size_t>(x.size());
  if (static_cast<std::size_t>(y.size()) != n || static_cast<std::size_t>(r.size()) != n)
    throw std::invalid_argument("x, y and r differ in length");
  p.x.assign(x.data(), x.data() + n);
  p.y.assign(y.data(), y.data() + n);
  p.radius.assign(r.data(), r.data() + n);
  Bonds touching;
  bool shared = false;
  {
    py::gil_scoped_release nogil;
    try {
      touching = find_bonds(p, 0.0); // every pair with a gap below 0: the overlaps
    } catch (const std::invalid_argument&) {
      shared = true; // find_bonds stops at the first shared centre: all of them below
    }
  }
  py::list found;
  if (shared) { // every pair of equal centres, by sorting them
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k)
      order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return p.x[a] != p.x[b] ? p.x[a] < p.x[b] : (p.y[a] != p.y[b] ? p.y[a] < p.y[b] : a < b);
    });
    for (std::size_t k = 1; k < n; ++k)
      if (p.x[order[k]] == p.x[order[k - 1]] && p.y[order[k]] == p.y[order[k - 1]])
        found.append(py::make_tuple(std::min(order[k - 1], order[k]),
                                    std::max(order[k - 1], order[k]),
                                    std::numeric_limits<double>::infinity()));
    return found;
  }
  for (std::size_t k = 0; k < touching.size(); ++k) {
    const auto i = static_cast<std::size_t>(touching.i[k]),
               j = static_cast<std::size_t>(touching.j[k]);
    const double overlap = -touching.gap[k];
    if (overlap > tolerance * std::min(p.radius[i], p.radius[j]))
      found.append(py::make_tuple(i, j, overlap));
  }
  return found;
}

} // namespace

void register_packing(py::module_& m) {
  m.def("_overlapping_pairs", &overlapping_pairs, py::arg("x"), py::arg("y"), py::arg("r"),
        py::arg("tolerance"),
        "(i, j, overlap) of the disks that overlap by more than tolerance times the smaller "
        "radius (overlap inf: a shared centre).");
}

} // namespace bdem::python
