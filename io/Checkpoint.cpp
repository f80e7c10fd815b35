#include "io/Checkpoint.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "io/Hdf5File.hpp"

namespace bdem {
namespace {

std::string dataset_name(std::string key) {
  std::replace(key.begin(), key.end(), '/', '.');
  return key;
}
std::string key_name(std::string name) {
  std::replace(name.begin(), name.end(), '.', '/');
  return name;
}

std::vector<std::string> members(hid_t group, const std::string& what) {
  H5G_info_t info{};
  if (H5Gget_info(group, &info) < 0) hdf5::fail(what + ": cannot list");
  std::vector<std::string> names;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len =
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0) hdf5::fail(what + ": cannot list");
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(len));
    names.push_back(name);
  }
  return names;
}

template <class T>
std::vector<T> read_all(hid_t group, const std::string& name, hid_t mem_type,
                        const std::string& what) {
  const hdf5::Handle set(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose, what + name);
  const hdf5::Handle space(H5Dget_space(set.get()), H5Sclose, what + name);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) hdf5::fail(what + name + ": cannot read its size");
  std::vector<T> v(static_cast<std::size_t>(n));
  if (n > 0 && H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    hdf5::fail(what + name + ": cannot read");
  return v;
}

} // namespace

void write_checkpoint(const std::filesystem::path& dir, const Checkpoint& c) {
  std::filesystem::create_directories(dir);
  TempFile tmp(temp_name(dir, "checkpoint.h5"));
  {
    const hdf5::QuietErrors quiet;
    const std::string what = (dir / "checkpoint.h5").string();
    hdf5::Handle file(H5Fcreate(tmp.path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                      H5Fclose, what + ": cannot create");
    hdf5::create_group(file.get(), "/real");
    hdf5::create_group(file.get(), "/integer");
    for (const auto& [key, v] : c.state.real)
      hdf5::write_dataset(file.get(), "/real/" + dataset_name(key), H5T_IEEE_F64LE,
                          H5T_NATIVE_DOUBLE, {v.size()}, v.data());
    for (const auto& [key, v] : c.state.integer)
      hdf5::write_dataset(file.get(), "/integer/" + dataset_name(key), H5T_STD_I64LE,
                          H5T_NATIVE_INT64, {v.size()}, v.data());
    hdf5::write_dataset(file.get(), "/case_toml", H5T_STD_U8LE, H5T_NATIVE_UCHAR,
                        {c.case_toml.size()}, c.case_toml.data());
    for (const auto& [name, text] :
         {std::pair{"/case_name", &c.case_name}, std::pair{"/case_file", &c.case_file}})
      hdf5::write_dataset(file.get(), name, H5T_STD_U8LE, H5T_NATIVE_UCHAR, {text->size()},
                          text->data());
    file.close(what + ": cannot finish writing");
  }
  tmp.commit(dir / "checkpoint.h5");
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  const std::string what = path.string() + ": ";
  if (!std::filesystem::exists(path)) throw std::runtime_error(what + "no such checkpoint");
  const hdf5::QuietErrors quiet;
  const hdf5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                          what + "cannot open as HDF5");
  Checkpoint c;
  for (const char* group : {"/real", "/integer"}) {
    if (H5Lexists(file.get(), group, H5P_DEFAULT) <= 0)
      throw std::runtime_error(what + "no " + group + " (not a bdem checkpoint)");
    const hdf5::Handle g(H5Gopen2(file.get(), group, H5P_DEFAULT), H5Gclose, what + group);
    for (const std::string& name : members(g.get(), what + group)) {
      if (group[1] == 'r')
        c.state.real[key_name(name)] = read_all<double>(g.get(), name, H5T_NATIVE_DOUBLE, what);
      else
        c.state.integer[key_name(name)] =
            read_all<std::int64_t>(g.get(), name, H5T_NATIVE_INT64, what);
    }
  }
  if (H5Lexists(file.get(), "/case_toml", H5P_DEFAULT) <= 0)
    throw std::runtime_error(what + "no /case_toml (not a bdem checkpoint)");
  const std::vector<unsigned char> text =
      read_all<unsigned char>(file.get(), "/case_toml", H5T_NATIVE_UCHAR, what);
  c.case_toml.assign(text.begin(), text.end());
  for (const auto& [name, text] :
       {std::pair{"/case_name", &c.case_name}, std::pair{"/case_file", &c.case_file}})
    if (H5Lexists(file.get(), name, H5P_DEFAULT) > 0) {
      const std::vector<unsigned char> v =
          read_all<unsigned char>(file.get(), name, H5T_NATIVE_UCHAR, what);
      text->assign(v.begin(), v.end());
    }
  return c;
}

} // namespace bdem
