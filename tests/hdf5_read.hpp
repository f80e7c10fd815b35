#pragma once
// What the writer tests share: reading result.h5 back with the HDF5 C API (a failed open fails
// the test instead of leaking), the text and folder listings of a result, a fresh folder per test
// (the model they write is tests/builders.hpp's tiny_model).
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)

namespace h5read {

/// Test-side owner of a hid_t; a failed open fails the test instead of leaking.
class H5 {
public:
  H5(hid_t id, herr_t (*closer)(hid_t)) : id_(id), closer_(closer) {}
  H5(H5&& other)
  noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  H5(const H5&) = delete;
  H5& operator=(const H5&) = delete;
  ~H5() {
    if (id_ >= 0) closer_(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

private:
  hid_t id_;
  herr_t (*closer_)(hid_t);
};

/// The dataset at `path`; a missing one fails the test (and the handle is not ok()).
inline H5 open_dataset(hid_t file, const std::string& path) {
  H5 set(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.ok()) ADD_FAILURE() << "no dataset " << path;
  return set;
}

inline std::vector<hsize_t> dims_of(hid_t file, const std::string& path) {
  const H5 set = open_dataset(file, path);
  if (!set.ok()) return {};
  H5 space(H5Dget_space(set.get()), H5Sclose);
  std::vector<hsize_t> dims(H5Sget_simple_extent_ndims(space.get()));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

template <class T>
std::vector<T> read_all(hid_t file, const std::string& path, hid_t mem_type) {
  const H5 set = open_dataset(file, path);
  if (!set.ok()) return {};
  H5 space(H5Dget_space(set.get()), H5Sclose);
  std::vector<T> v(H5Sget_simple_extent_npoints(space.get()));
  if (!v.empty()) {
    EXPECT_GE(H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0) << path;
  }
  return v;
}

/// A scalar attribute that must be a variable-length UTF-8 string.
inline std::string string_attr(hid_t file, const char* name) {
  H5 attr(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
  if (!attr.ok()) {
    ADD_FAILURE() << "no attribute " << name;
    return {};
  }
  H5 type(H5Aget_type(attr.get()), H5Tclose);
  EXPECT_EQ(H5Tget_class(type.get()), H5T_STRING);
  EXPECT_TRUE(H5Tis_variable_str(type.get()) > 0);
  EXPECT_EQ(H5Tget_cset(type.get()), H5T_CSET_UTF8);
  H5 mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem.get(), H5T_VARIABLE);
  H5Tset_cset(mem.get(), H5T_CSET_UTF8);
  char* raw = nullptr;
  EXPECT_GE(H5Aread(attr.get(), mem.get(), &raw), 0);
  std::string s = raw ? raw : "";
  H5free_memory(raw);
  return s;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The names in `dir`, sorted.
inline std::vector<std::string> names_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// Gives each test a fresh, empty folder base_ (TMP/<prefix><pid>_<test name>), removed with all
/// that is in it when the test ends.
class ScratchFolderTest : public ::testing::Test {
protected:
  explicit ScratchFolderTest(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    base_ = std::filesystem::temp_directory_path() /
            (prefix_ + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(base_);
    std::filesystem::create_directories(base_);
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(base_, ignored);
  }
  std::filesystem::path base_;

private:
  std::string prefix_;
};

} // namespace h5read
