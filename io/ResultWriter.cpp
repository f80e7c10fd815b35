#include "io/ResultWriter.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace bdem {
namespace {

namespace fs = std::filesystem;

// --- HDF5 plumbing -------------------------------------------------------------------------------

// Walked upward, entry 0 is the innermost failure (e.g. the errno of an open); the outer entries
// only repeat which API call gave up.
herr_t keep_innermost(unsigned n, const H5E_error2_t* err, void* data) {
  if (n == 0 && err->desc != nullptr) *static_cast<std::string*>(data) = err->desc;
  return 0;
}

[[noreturn]] void fail_hdf5(const std::string& what) {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, keep_innermost, &detail);
  H5Eclear2(H5E_DEFAULT);
  throw std::runtime_error(detail.empty() ? what : what + " (" + detail + ")");
}

/// Owns one hid_t, so every exit path closes it.
class Handle {
public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer, const std::string& what) : id_(id), closer_(closer) {
    if (id_ < 0) fail_hdf5(what);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) closer_(id_);
  }
  hid_t get() const { return id_; }

  /// Closing a file flushes it, so that close can fail and must not go unreported the way the
  /// destructor's would.
  void close(const std::string& what) {
    if (closer_(std::exchange(id_, H5I_INVALID_HID)) < 0) fail_hdf5(what);
  }

private:
  hid_t id_;
  Closer closer_;
};

/// The writer silences HDF5's own printing of its error stack (errors reach the caller through our
/// exception) and restores whatever handler the process had before.
class QuietHdf5Errors {
public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

void create_group(hid_t file, const std::string& path) {
  Handle group(H5Gcreate2(file, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               "cannot create group " + path);
}

/// File types are spelled out (little-endian IEEE / two's complement) so the file reads the same
/// on any machine; the memory types are the native ones HDF5 converts from.
template <class T>
void write_dataset(hid_t file, const std::string& path, hid_t file_type, hid_t mem_type,
                   const std::vector<hsize_t>& dims, const std::vector<T>& values) {
  const std::string what = "cannot write dataset " + path;
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               what);
  Handle set(
      H5Dcreate2(file, path.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, what);
  // An empty vector's data() may be null, which H5Dwrite refuses even for an empty selection;
  // the zero-size dataset itself is complete without a write.
  if (!values.empty() &&
      H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    fail_hdf5(what);
}

void write_scalar_attribute(hid_t object, const std::string& name, hid_t file_type, hid_t mem_type,
                            const void* value) {
  const std::string what = "cannot write parameter '" + name + "'";
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, what);
  Handle attr(H5Acreate2(object, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, what);
  if (H5Awrite(attr.get(), mem_type, value) < 0) fail_hdf5(what);
}

void write_hdf5(const fs::path& path, const StaticOutput& out) {
  const Model& model = *out.model;
  const Particles& p = model.particles;
  const Bonds& b = model.bonds;
  const hsize_t n = p.size();
  const hsize_t m = b.size();

  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
              "cannot create " + path.string());

  create_group(file.get(), "/particles");
  create_group(file.get(), "/bonds");
  create_group(file.get(), "/solution");

  std::vector<double> position(2 * n);
  for (std::size_t k = 0; k < n; ++k) {
    position[2 * k] = p.x[k];
    position[2 * k + 1] = p.y[k];
  }
  write_dataset(file.get(), "/particles/position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 2},
                position);
  write_dataset(file.get(), "/particles/radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n}, p.radius);

  std::vector<std::int64_t> pairs(2 * m);
  for (std::size_t k = 0; k < m; ++k) {
    pairs[2 * k] = b.i[k];
    pairs[2 * k + 1] = b.j[k];
  }
  write_dataset(file.get(), "/bonds/pairs", H5T_STD_I64LE, H5T_NATIVE_INT64, {m, 2}, pairs);

  write_dataset(file.get(), "/solution/displacement", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 3},
                out.displacement);
  // Only for result.xdmf: an XDMF vector has three components, and the (ux, uy, 0) it needs cannot
  // be cut out of /solution/displacement by any DataItem that ParaView's XDMF 3 reader evaluates.
  std::vector<double> xyz(3 * n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    xyz[3 * k] = out.displacement[3 * k];
    xyz[3 * k + 1] = out.displacement[3 * k + 1];
  }
  write_dataset(file.get(), "/solution/displacement_xyz", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 3},
                xyz);
  std::vector<double> forces(3 * m);
  for (std::size_t k = 0; k < m; ++k) {
    forces[3 * k] = out.bond_forces[k].normal;
    forces[3 * k + 1] = out.bond_forces[k].shear;
    forces[3 * k + 2] = out.bond_forces[k].moment;
  }
  write_dataset(file.get(), "/solution/bond_force", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {m, 3},
                forces);

  // A file id stands for its root group, which is where the parameters live.
  for (const auto& [name, value] : out.numeric_parameters)
    write_scalar_attribute(file.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
  if (!out.text_parameters.empty()) {
    // Variable-length UTF-8, so h5py hands scripts a str rather than padded bytes.
    Handle text(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create the string type");
    if (H5Tset_size(text.get(), H5T_VARIABLE) < 0 || H5Tset_cset(text.get(), H5T_CSET_UTF8) < 0)
      fail_hdf5("cannot create the string type");
    for (const auto& [name, value] : out.text_parameters) {
      const char* c_str = value.c_str();
      write_scalar_attribute(file.get(), name, text.get(), text.get(), &c_str);
    }
  }

  file.close("cannot close " + path.string());
}

// --- XDMF ----------------------------------------------------------------------------------------

/// Written against what ParaView's XDMF 3 reader (5.11) really does, which is narrower than the
/// XDMF 2 format it inherits: it skips HyperSlab and Function DataItems ("unrecognized array type")
/// and gives a Polyvertex without connectivity no cells at all. So every array is a direct
/// reference into result.h5, the vector comes from /solution/displacement_xyz, and the connectivity
/// 0..n-1 is written inline. Heavy data is referenced by bare file name: readers resolve it against
/// the .xdmf's own folder, so a result folder can be moved or copied whole.
std::string xdmf_text(std::size_t n) {
  const auto hdf = [n](const char* dims_after_n, const char* dataset) {
    std::ostringstream d;
    d << "<DataItem Dimensions=\"" << n << dims_after_n
      << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">result.h5:" << dataset
      << "</DataItem>";
    return d.str();
  };
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<Xdmf Version=\"3.0\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"particles\" GridType=\"Uniform\">\n"
    << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
    << "\" NodesPerElement=\"1\"";
  if (n == 0) {
    // An empty inline array trips both of ParaView's readers, and there are no cells to list.
    x << "/>\n";
  } else {
    x << ">\n"
      << "        <DataItem Dimensions=\"" << n
      << "\" NumberType=\"Int\" Precision=\"8\" Format=\"XML\">";
    for (std::size_t k = 0; k < n; ++k)
      x << (k % 20 == 0 ? "\n          " : " ") << k;
    x << "\n        </DataItem>\n"
      << "      </Topology>\n";
  }
  x << "      <Geometry GeometryType=\"XY\">\n"
    << "        " << hdf(" 2", "/particles/position") << "\n"
    << "      </Geometry>\n"
    << "      <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
    << "        " << hdf("", "/particles/radius") << "\n"
    << "      </Attribute>\n"
    << "      <Attribute Name=\"displacement\" AttributeType=\"Vector\" Center=\"Node\">\n"
    << "        " << hdf(" 3", "/solution/displacement_xyz") << "\n"
    << "      </Attribute>\n"
    // Matrix, not Vector: theta is no z displacement, so this must not become the active vector.
    << "      <Attribute Name=\"ux_uy_theta\" AttributeType=\"Matrix\" Center=\"Node\">\n"
    << "        " << hdf(" 3", "/solution/displacement") << "\n"
    << "      </Attribute>\n"
    << "    </Grid>\n"
    << "  </Domain>\n"
    << "</Xdmf>\n";
  return x.str();
}

void write_text_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
  f.write(text.data(), static_cast<std::streamsize>(text.size()));
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

// --- files and folders ---------------------------------------------------------------------------

/// Without this, a crash soon after the rename can leave the final name pointing at blocks that
/// never reached the disk: the rename is atomic, the data behind it is not.
void sync_file(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw std::runtime_error("cannot sync " + path.string() + ": " + std::strerror(err));
}

/// Removes the temporary on every path that does not commit it.
class TempFile {
public:
  explicit TempFile(fs::path path) : path_(std::move(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (!path_.empty()) {
      std::error_code ignored;
      fs::remove(path_, ignored);
    }
  }
  const fs::path& path() const { return path_; }
  void commit(const fs::path& final_path) {
    sync_file(path_);
    commit_file(path_.string(), final_path.string());
    path_.clear();
  }

private:
  fs::path path_;
};

fs::path temp_name(const fs::path& folder, const std::string& name) {
  // The pid keeps two runs writing into the same folder from clobbering each other's temporary.
  return folder / ("." + name + ".tmp-" + std::to_string(::getpid()));
}

/// Empty when `out` can be written; otherwise what is wrong with it.
std::string check(const StaticOutput& out) {
  if (out.model == nullptr) return "no model given";
  const Particles& p = out.model->particles;
  const Bonds& b = out.model->bonds;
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
  if (out.displacement.size() != 3 * n)
    return "displacement has " + std::to_string(out.displacement.size()) +
           " values, expected 3 per particle = " + std::to_string(3 * n);
  if (out.bond_forces.size() != m)
    return "bond_forces has " + std::to_string(out.bond_forces.size()) +
           " entries, expected one per bond = " + std::to_string(m);
  for (const auto& [name, value] : out.numeric_parameters) {
    if (name.empty()) return "a parameter has an empty name";
    if (out.text_parameters.count(name) != 0)
      return "parameter '" + name + "' is given both as a number and as text";
  }
  for (const auto& [name, value] : out.text_parameters) {
    if (name.empty()) return "a parameter has an empty name";
    // The attribute is a C string: anything after a NUL would be dropped silently.
    if (value.find('\0') != std::string::npos)
      return "text parameter '" + name + "' contains a NUL character";
  }
  return {};
}

} // namespace

void commit_file(const std::string& tmp, const std::string& final_path) {
  std::error_code ec;
  fs::rename(tmp, final_path, ec);
  if (ec)
    throw std::runtime_error("cannot move " + tmp + " to " + final_path + ": " + ec.message());
}

void write_static_result(const std::string& dir, const StaticOutput& out) {
  const fs::path folder = dir.empty() ? fs::path(".") : fs::path(dir);
  const fs::path h5_final = folder / "result.h5";
  const fs::path xdmf_final = folder / "result.xdmf";
  const auto failed = [](const fs::path& target, const std::string& what) {
    return std::runtime_error("cannot write " + target.string() + ": " + what);
  };

  // Checked before anything touches the disk, so bad input cannot cost an earlier result.
  if (const std::string problem = check(out); !problem.empty()) throw failed(h5_final, problem);

  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder))
    throw failed(h5_final, "cannot create output folder " + folder.string() +
                               (ec ? ": " + ec.message() : ": not a directory"));

  TempFile h5_tmp(temp_name(folder, "result.h5"));
  try {
    const QuietHdf5Errors quiet;
    write_hdf5(h5_tmp.path(), out);
  } catch (const std::exception& e) {
    throw failed(h5_final, e.what());
  }

  TempFile xdmf_tmp(temp_name(folder, "result.xdmf"));
  try {
    write_text_file(xdmf_tmp.path(), xdmf_text(out.model->particles.size()));
  } catch (const std::exception& e) {
    throw failed(xdmf_final, e.what());
  }

  // Two renames cannot be one atomic step. The .h5 goes first because it is the result; the .xdmf
  // only describes it, and depends on nothing but the particle count.
  try {
    h5_tmp.commit(h5_final);
  } catch (const std::exception& e) {
    throw failed(h5_final, e.what());
  }
  try {
    xdmf_tmp.commit(xdmf_final);
  } catch (const std::exception& e) {
    throw failed(xdmf_final, e.what());
  }
}

} // namespace bdem
