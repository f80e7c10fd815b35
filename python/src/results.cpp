#include "results.hpp"

#include <hdf5.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/Hdf5File.hpp"

namespace py = pybind11;

namespace bdem::python {
namespace {

template <class T>
py::array read_as(hid_t dataset, hid_t mem_type, const std::vector<hsize_t>& dims,
                  const std::string& what) {
  std::vector<py::ssize_t> shape(dims.begin(), dims.end());
  py::array_t<T> a(shape);
  if (a.size() > 0 &&
      H5Dread(dataset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.mutable_data()) < 0)
    hdf5::fail("cannot read " + what);
  return a;
}

// One dataset of an HDF5 file: reals as float64, 1-byte integers (bond_broken) as int8, other
// integers as int64.
py::array read_dataset(const std::string& path, const std::string& name) {
  const std::string what = path + ":" + name;
  hdf5::QuietErrors quiet;
  hdf5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                    "cannot open " + path);
  if (H5Lexists(file.get(), name.c_str(), H5P_DEFAULT) <= 0)
    throw std::runtime_error(path + " has no dataset " + name);
  hdf5::Handle set(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT), H5Dclose,
                   "cannot open " + what);
  hdf5::Handle space(H5Dget_space(set.get()), H5Sclose, "cannot read the shape of " + what);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) hdf5::fail("cannot read the shape of " + what);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  hdf5::Handle type(H5Dget_type(set.get()), H5Tclose, "cannot read the type of " + what);
  switch (H5Tget_class(type.get())) {
  case H5T_FLOAT:
    return read_as<double>(set.get(), H5T_NATIVE_DOUBLE, dims, what);
  case H5T_INTEGER:
    if (H5Tget_size(type.get()) == 1)
      return read_as<std::int8_t>(set.get(), H5T_NATIVE_INT8, dims, what);
    return read_as<std::int64_t>(set.get(), H5T_NATIVE_INT64, dims, what);
  default:
    throw std::runtime_error(what + " is neither reals nor integers");
  }
}

// The names in one group ("/frames": "0", "1", ..., "step", "time"), in HDF5's name order.
std::vector<std::string> group_names(const std::string& path, const std::string& group) {
  hdf5::QuietErrors quiet;
  hdf5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                    "cannot open " + path);
  if (H5Lexists(file.get(), group.c_str(), H5P_DEFAULT) <= 0) return {};
  hdf5::Handle g(H5Gopen2(file.get(), group.c_str(), H5P_DEFAULT), H5Gclose,
                 "cannot open " + path + ":" + group);
  H5G_info_t info;
  if (H5Gget_info(g.get(), &info) < 0) hdf5::fail("cannot list " + path + ":" + group);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t n =
        H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (n < 0) hdf5::fail("cannot list " + path + ":" + group);
    std::string name(static_cast<std::size_t>(n), '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(),
                       static_cast<std::size_t>(n) + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

// One CSV line's fields; a field in double quotes may hold commas and "" for a quote.
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        fields.back() += ch;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      fields.emplace_back();
    } else if (ch != '\r') {
      fields.back() += ch;
    }
  }
  return fields;
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// A CSV table as [(name, column)]: a column of numbers (empty cells NaN) as float64, any other as
// a list of str.
py::list read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + " is empty");
  const std::vector<std::string> names = csv_fields(line);
  std::vector<std::vector<std::string>> cells(names.size());
  long row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    const auto f = csv_fields(line);
    if (f.size() != names.size())
      throw std::runtime_error(path + ":" + std::to_string(row) + ": " + std::to_string(f.size()) +
                               " fields, the header has " + std::to_string(names.size()));
    for (std::size_t k = 0; k < f.size(); ++k)
      cells[k].push_back(f[k]);
  }
  py::list table;
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::vector<double> numbers(cells[k].size());
    bool numeric = false, text = false;
    for (std::size_t i = 0; i < cells[k].size(); ++i) {
      if (cells[k][i].empty()) {
        numbers[i] = std::nan("");
      } else if (parse_number(cells[k][i], numbers[i])) {
        numeric = true;
      } else {
        text = true;
      }
    }
    if (numeric && !text)
      table.append(py::make_tuple(
          names[k], py::array_t<double>(static_cast<py::ssize_t>(numbers.size()), numbers.data())));
    else
      table.append(py::make_tuple(names[k], py::cast(cells[k])));
  }
  return table;
}

} // namespace

void register_results(py::module_& m) {
  m.def("_read_dataset", &read_dataset, py::arg("path"), py::arg("name"),
        "One dataset of an HDF5 file as a numpy array (a copy).");
  m.def("_group_names", &group_names, py::arg("path"), py::arg("group"),
        "The names in one group of an HDF5 file (empty when there is no such group).");
  m.def("_read_csv", &read_csv, py::arg("path"),
        "A CSV table as a list of (name, column): numbers as float64 arrays, text as lists.");
}

} // namespace bdem::python
