#include "io/Hdf5File.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "io/OutputSet.hpp"
#include "io/ResultWriter.hpp"

namespace bdem {

namespace fs = std::filesystem;

namespace hdf5 {
namespace {

// Walked upward, entry 0 is the innermost failure (e.g. the errno of an open); the outer entries
// only repeat which API call gave up.
herr_t keep_innermost(unsigned n, const H5E_error2_t* err, void* data) {
  if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(data) = err->desc;
  return 0;
}

/// The sec2 driver's innermost entry carries the OS reason in a long record ("file write failed:
/// time = ..., errno = 28, error message = 'No space left on device', buf = ..."): its head and
/// the reason are what a user needs.
std::string readable(const std::string& detail) {
  const std::string key = "error message = '";
  const auto at = detail.find(key);
  if (at == std::string::npos) return detail;
  const auto end = detail.find('\'', at + key.size());
  const std::string reason = detail.substr(at + key.size(), end - at - key.size());
  const auto colon = detail.find_first_of(":,");
  return (colon < at ? detail.substr(0, colon) + ": " : std::string()) + reason;
}

/// HDF5 1.10 crashes in its exit handler (H5F__close_cb) after a file whose close failed, so a
/// full disk would end in a segmentation fault instead of the error it reported. Its own
/// handler is off; ours shuts the library down only when no close failed (the process is ending
/// anyway, and the file's temporary is gone).
bool close_failed = false;
void shut_down() {
  if (!close_failed) H5close();
}
[[maybe_unused]] const bool exit_handler_installed = [] {
  H5dont_atexit();
  return std::atexit(shut_down) == 0;
}();

} // namespace

void fail(const std::string& what) {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, keep_innermost, &detail);
  H5Eclear2(H5E_DEFAULT);
  throw std::runtime_error(detail.empty() ? what : what + " (" + readable(detail) + ")");
}

Handle::Handle(hid_t id, Closer closer, const std::string& what) : id_(id), closer_(closer) {
  if (id_ < 0) fail(what);
}

Handle::~Handle() {
  if (id_ >= 0) closer_(id_);
}

void Handle::close(const std::string& what) {
  if (closer_(std::exchange(id_, H5I_INVALID_HID)) < 0) {
    close_failed = true;
    fail(what);
  }
}

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() {
  H5Eset_auto2(H5E_DEFAULT, func_, data_);
}

void create_group(hid_t parent, const std::string& path) {
  Handle group(H5Gcreate2(parent, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               "cannot create group " + path);
  group.close("cannot create group " + path);
}

void write_dataset(hid_t parent, const std::string& path, hid_t file_type, hid_t mem_type,
                   const std::vector<hsize_t>& dims, const void* values) {
  const std::string what = "cannot write dataset " + path;
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               what);
  Handle set(H5Dcreate2(parent, path.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose, what);
  // An empty vector's data() may be null, which H5Dwrite refuses even for an empty selection; the
  // zero-size dataset itself is complete without a write.
  if (H5Sget_simple_extent_npoints(space.get()) > 0 &&
      H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0)
    fail(what);
  // The data may still be in HDF5's buffers, written only now: a destructor's close would lose a
  // failure of that write.
  set.close(what);
}

void write_scalar_attribute(hid_t object, const std::string& name, hid_t file_type, hid_t mem_type,
                            const void* value, const std::string& kind) {
  const std::string what = "cannot write " + kind + " '" + name + "'";
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, what);
  Handle attr(H5Acreate2(object, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, what);
  if (H5Awrite(attr.get(), mem_type, value) < 0) fail(what);
  attr.close(what);
}

void write_model(hid_t file, const Model& model) {
  const Particles& p = model.particles;
  const Bonds& b = model.bonds;
  const hsize_t n = p.size();
  const hsize_t m = b.size();

  // x, y per particle in 2D; x, y, z in 3D (the spheres of a 3D model).
  const hsize_t dim = p.is_3d() ? 3 : 2;
  std::vector<double> position(dim * n);
  for (std::size_t k = 0; k < n; ++k) {
    position[dim * k] = p.x[k];
    position[dim * k + 1] = p.y[k];
    if (dim == 3) position[dim * k + 2] = p.z[k];
  }
  write_dataset(file, "/particles/position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, dim},
                position.data());
  write_dataset(file, "/particles/radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n}, p.radius.data());

  std::vector<std::int64_t> pairs(2 * m);
  for (std::size_t k = 0; k < m; ++k) {
    pairs[2 * k] = b.i[k];
    pairs[2 * k + 1] = b.j[k];
  }
  write_dataset(file, "/bonds/pairs", H5T_STD_I64LE, H5T_NATIVE_INT64, {m, 2}, pairs.data());
}

void write_parameters(hid_t object, const std::map<std::string, double>& numeric,
                      const std::map<std::string, std::string>& text, const std::string& kind) {
  for (const auto& [name, value] : numeric)
    write_scalar_attribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, kind);
  if (text.empty()) return;
  // Variable-length UTF-8, so h5py hands scripts a str rather than padded bytes.
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create the string type");
  if (H5Tset_size(type.get(), H5T_VARIABLE) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0)
    fail("cannot create the string type");
  for (const auto& [name, value] : text) {
    const char* c_str = value.c_str();
    write_scalar_attribute(object, name, type.get(), type.get(), &c_str, kind);
  }
}

} // namespace hdf5

// --- XDMF ----------------------------------------------------------------------------------------

namespace xdmf {

void write_polyvertex_topology(std::ostream& x, const std::string& indent, std::size_t n) {
  x << indent << "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
    << "\" NodesPerElement=\"1\"";
  if (n == 0) {
    // An empty inline array trips both of ParaView's readers, and there are no cells to list.
    x << "/>\n";
    return;
  }
  x << ">\n"
    << indent << "  <DataItem Dimensions=\"" << n
    << "\" NumberType=\"Int\" Precision=\"8\" Format=\"XML\">";
  const std::string new_line = "\n" + indent + "    ";
  for (std::size_t k = 0; k < n; ++k) {
    if (k % 20 == 0)
      x << new_line;
    else
      x << ' ';
    x << k;
  }
  x << "\n" << indent << "  </DataItem>\n" << indent << "</Topology>\n";
}

std::string component_names(const DofLayout& layout) {
  std::string s;
  for (int c = 0; c < layout.components; ++c) {
    if (c > 0) s += '_';
    s += layout.name[static_cast<std::size_t>(c)];
  }
  return s;
}

} // namespace xdmf

// --- checks --------------------------------------------------------------------------------------

std::string validate_model(const Model& model) {
  const Particles& p = model.particles;
  const Bonds& b = model.bonds;
  const std::size_t n = p.size();
  const std::size_t m = b.size();
  if (p.y.size() != n || p.radius.size() != n)
    return "particle arrays differ in length (x " + std::to_string(n) + ", y " +
           std::to_string(p.y.size()) + ", radius " + std::to_string(p.radius.size()) + ")";
  if (b.j.size() != m)
    return "bond arrays differ in length (i " + std::to_string(m) + ", j " +
           std::to_string(b.j.size()) + ")";
  for (std::size_t k = 0; k < m; ++k)
    if (b.i[k] < 0 || b.j[k] < 0 || static_cast<std::size_t>(b.i[k]) >= n ||
        static_cast<std::size_t>(b.j[k]) >= n)
      return "bond " + std::to_string(k) + " joins particles " + std::to_string(b.i[k]) + " and " +
             std::to_string(b.j[k]) + ", but there are " + std::to_string(n) + " particles";
  return {};
}

std::string validate_parameters(const std::map<std::string, double>& numeric,
                                const std::map<std::string, std::string>& text) {
  for (const auto& [name, value] : numeric) {
    if (name.empty()) return "a parameter has an empty name";
    if (text.count(name) != 0)
      return "parameter '" + name + "' is given both as a number and as text";
  }
  for (const auto& [name, value] : text) {
    if (name.empty()) return "a parameter has an empty name";
    // The attribute is a C string: anything after a NUL would be dropped silently.
    if (value.find('\0') != std::string::npos)
      return "text parameter '" + name + "' contains a NUL character";
  }
  return {};
}

// --- files ---------------------------------------------------------------------------------------

void TempFile::discard() noexcept {
  if (path_.empty()) return;
  std::error_code ignored;
  fs::remove(path_, ignored);
  path_.clear();
}

void TempFile::commit(const fs::path& final_path) {
  // Without the sync, a crash soon after the rename can leave the final name pointing at blocks
  // that never reached the disk: the rename is atomic, the data behind it is not.
  sync_path(path_);
  commit_file(path_.string(), final_path.string());
  path_.clear();
}

fs::path temp_name(const fs::path& folder, const std::string& name) {
  return temp_name(folder, name, ::getpid());
}

void write_text_file(const fs::path& path, const std::string& text) {
  OutputFile f(path);
  f.write(text);
  f.close();
}

} // namespace bdem
