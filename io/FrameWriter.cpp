#include "io/FrameWriter.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <locale>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "io/ResultWriter.hpp"

namespace bdem {
namespace {

namespace fs = std::filesystem;

// --- HDF5 plumbing (the same as ResultWriter.cpp's until the two share it) -----------------------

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

/// Errors reach the caller through our exception, so HDF5's own printing of its error stack is
/// silenced for the duration of each call, and whatever handler the process had comes back after.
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

void create_group(hid_t parent, const std::string& path) {
  Handle group(H5Gcreate2(parent, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               "cannot create group " + path);
}

/// Takes a pointer rather than a vector so the caller's displacement and velocity go to the file
/// without a copy. File types are spelled out (little-endian) so the file reads the same anywhere.
void write_dataset(hid_t parent, const std::string& path, hid_t file_type, hid_t mem_type,
                   const std::vector<hsize_t>& dims, const void* values) {
  const std::string what = "cannot write dataset " + path;
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               what);
  Handle set(H5Dcreate2(parent, path.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose, what);
  // H5Dwrite refuses a null buffer even for an empty selection; the empty dataset is complete.
  if (H5Sget_simple_extent_npoints(space.get()) > 0 &&
      H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0)
    fail_hdf5(what);
}

void write_scalar_attribute(hid_t object, const std::string& name, hid_t file_type, hid_t mem_type,
                            const void* value) {
  const std::string what = "cannot write attribute '" + name + "'";
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, what);
  Handle attr(H5Acreate2(object, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose, what);
  if (H5Awrite(attr.get(), mem_type, value) < 0) fail_hdf5(what);
}

// --- files ---------------------------------------------------------------------------------------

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

/// A temporary that is removed on every path that does not commit it.
class TempFile {
public:
  TempFile() = default;
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() { discard(); }

  void claim(fs::path path) { path_ = std::move(path); }
  const fs::path& path() const { return path_; }
  void discard() noexcept {
    if (path_.empty()) return;
    std::error_code ignored;
    fs::remove(path_, ignored);
    path_.clear();
  }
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

void write_text_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
  f.write(text.data(), static_cast<std::streamsize>(text.size()));
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

// --- checks --------------------------------------------------------------------------------------

/// Empty when the model's arrays agree with each other; otherwise what is wrong.
std::string check_model(const Model& model) {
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

std::string check_parameters(const std::map<std::string, double>& numeric,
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

// --- XDMF ----------------------------------------------------------------------------------------

/// Shortest text that reads back as the same double, so a frame's Time matches /frames/time.
std::string exact(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

/// The same constraints as ResultWriter's xdmf_text (ParaView 5.11's XDMF 3 reader evaluates only
/// direct HDF references, and makes Polyvertex cells only from explicit connectivity), applied to a
/// Temporal collection. The n connectivity integers are the bulk of the text, so only the first
/// frame spells them out; the others pull that Topology element in by XInclude, which both of
/// ParaView's XDMF readers resolve (the XDMF 3 one also reuses the item it already built).
std::string xdmf_text(std::size_t n, const std::vector<double>& times) {
  const auto hdf = [n](const char* dims_after_n, const std::string& dataset) {
    std::ostringstream d;
    d.imbue(std::locale::classic());
    d << "<DataItem Dimensions=\"" << n << dims_after_n
      << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">result.h5:" << dataset
      << "</DataItem>";
    return d.str();
  };
  std::ostringstream x;
  // A locale with digit grouping would turn 1000 into "1,000" in Dimensions.
  x.imbue(std::locale::classic());
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
    << "  <Domain>\n"
    << "    <Grid Name=\"frames\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t f = 0; f < times.size(); ++f) {
    const std::string frame = "/frames/" + std::to_string(f);
    x << "      <Grid Name=\"frame_" << f << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << exact(times[f]) << "\"/>\n";
    if (f > 0) {
      // element() counts child elements from 1: Xdmf, Domain, the collection, its first Grid, and
      // in it Time then Topology.
      x << "        <xi:include xpointer=\"element(/1/1/1/1/2)\"/>\n";
    } else {
      x << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
        << "\" NodesPerElement=\"1\"";
      if (n == 0) {
        // An empty inline array trips both of ParaView's readers, and there are no cells to list.
        x << "/>\n";
      } else {
        x << ">\n"
          << "          <DataItem Dimensions=\"" << n
          << "\" NumberType=\"Int\" Precision=\"8\" Format=\"XML\">";
        for (std::size_t k = 0; k < n; ++k)
          x << (k % 20 == 0 ? "\n            " : " ") << k;
        x << "\n          </DataItem>\n"
          << "        </Topology>\n";
      }
    }
    x << "        <Geometry GeometryType=\"XY\">\n"
      << "          " << hdf(" 2", "/particles/position") << "\n"
      << "        </Geometry>\n"
      << "        <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << "          " << hdf("", "/particles/radius") << "\n"
      << "        </Attribute>\n"
      << "        <Attribute Name=\"displacement\" AttributeType=\"Vector\" Center=\"Node\">\n"
      << "          " << hdf(" 3", frame + "/displacement_xyz") << "\n"
      << "        </Attribute>\n"
      << "        <Attribute Name=\"velocity\" AttributeType=\"Matrix\" Center=\"Node\">\n"
      << "          " << hdf(" 3", frame + "/velocity") << "\n"
      << "        </Attribute>\n"
      // Matrix, not Vector: theta is no z displacement, so this must not become the active vector.
      << "        <Attribute Name=\"ux_uy_theta\" AttributeType=\"Matrix\" Center=\"Node\">\n"
      << "          " << hdf(" 3", frame + "/displacement") << "\n"
      << "        </Attribute>\n"
      << "      </Grid>\n";
  }
  x << "    </Grid>\n"
    << "  </Domain>\n"
    << "</Xdmf>\n";
  return x.str();
}

std::runtime_error failed(const fs::path& target, const std::string& what) {
  return std::runtime_error("cannot write " + target.string() + ": " + what);
}

} // namespace

struct FrameWriter::Impl {
  enum class State { open, finished, failed };

  fs::path h5_final, xdmf_final;
  std::size_t n = 0, m = 0; ///< the sizes /particles and /bonds were written with
  // Declared before `file`, so the file is closed before its temporary is removed.
  TempFile h5_tmp, xdmf_tmp;
  std::optional<Handle> file;
  std::vector<std::int64_t> steps;
  std::vector<double> times;
  std::vector<double> buffer; ///< reused by every frame for the arrays that need rearranging
  State state = State::open;

  Impl(const std::string& dir, const Model& model);
  void write_frame(long step, double time, const std::vector<double>& displacement,
                   const std::vector<double>& velocity, const std::vector<BondForce>& bond_forces);
  void finish_hdf5(const std::map<std::string, double>& numeric,
                   const std::map<std::string, std::string>& text);

  /// Leaves nothing behind and refuses any further use: after a failed write the file's contents
  /// are unknown.
  void abandon() noexcept {
    const QuietHdf5Errors quiet;
    state = State::failed;
    file.reset();
    h5_tmp.discard();
    xdmf_tmp.discard();
  }
  void require_open() const {
    if (state == State::finished)
      throw std::logic_error("cannot write " + h5_final.string() + ": it is already finished");
    if (state == State::failed) throw failed(h5_final, "an earlier write to it failed");
  }
};

FrameWriter::Impl::Impl(const std::string& dir, const Model& model) {
  const fs::path folder = dir.empty() ? fs::path(".") : fs::path(dir);
  h5_final = folder / "result.h5";
  xdmf_final = folder / "result.xdmf";
  if (const std::string problem = check_model(model); !problem.empty())
    throw failed(h5_final, problem);

  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder))
    throw failed(h5_final, "cannot create output folder " + folder.string() +
                               (ec ? ": " + ec.message() : ": not a directory"));

  const Particles& p = model.particles;
  const Bonds& b = model.bonds;
  n = p.size();
  m = b.size();
  try {
    const QuietHdf5Errors quiet;
    h5_tmp.claim(temp_name(folder, "result.h5"));
    file.emplace(H5Fcreate(h5_tmp.path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                 H5Fclose, "cannot create " + h5_tmp.path().string());
    const hid_t f = file->get();
    create_group(f, "/particles");
    create_group(f, "/bonds");
    create_group(f, "/frames");

    std::vector<double> position(2 * n);
    for (std::size_t k = 0; k < n; ++k) {
      position[2 * k] = p.x[k];
      position[2 * k + 1] = p.y[k];
    }
    write_dataset(f, "/particles/position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 2},
                  position.data());
    write_dataset(f, "/particles/radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n}, p.radius.data());
    std::vector<std::int64_t> pairs(2 * m);
    for (std::size_t k = 0; k < m; ++k) {
      pairs[2 * k] = b.i[k];
      pairs[2 * k + 1] = b.j[k];
    }
    write_dataset(f, "/bonds/pairs", H5T_STD_I64LE, H5T_NATIVE_INT64, {m, 2}, pairs.data());
    if (H5Fflush(f, H5F_SCOPE_LOCAL) < 0) fail_hdf5("cannot flush " + h5_tmp.path().string());
  } catch (const std::exception& e) {
    abandon();
    throw failed(h5_final, e.what());
  }
}

void FrameWriter::Impl::write_frame(long step, double time, const std::vector<double>& displacement,
                                    const std::vector<double>& velocity,
                                    const std::vector<BondForce>& bond_forces) {
  const hid_t f = file->get();
  const std::string name = "/frames/" + std::to_string(steps.size());
  Handle group(H5Gcreate2(f, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               "cannot create group " + name);
  const hid_t g = group.get();

  write_dataset(g, "displacement", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 3}, displacement.data());
  // Only for result.xdmf: an XDMF vector has three components, and ParaView's XDMF 3 reader cannot
  // cut (ux, uy, 0) out of displacement with any DataItem it evaluates.
  buffer.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    buffer[3 * k] = displacement[3 * k];
    buffer[3 * k + 1] = displacement[3 * k + 1];
    buffer[3 * k + 2] = 0.0;
  }
  write_dataset(g, "displacement_xyz", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 3}, buffer.data());
  write_dataset(g, "velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 3}, velocity.data());
  buffer.resize(3 * m);
  for (std::size_t k = 0; k < m; ++k) {
    buffer[3 * k] = bond_forces[k].normal;
    buffer[3 * k + 1] = bond_forces[k].shear;
    buffer[3 * k + 2] = bond_forces[k].moment;
  }
  write_dataset(g, "bond_force", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {m, 3}, buffer.data());

  const std::int64_t step64 = step;
  write_scalar_attribute(g, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, &step64);
  write_scalar_attribute(g, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &time);
  group.close("cannot close group " + name);
  // Out of HDF5's caches and into the file, so whoever watches the temporary sees the run advance
  // frame by frame instead of in bursts whenever a cache happens to fill.
  if (H5Fflush(f, H5F_SCOPE_LOCAL) < 0) fail_hdf5("cannot flush " + h5_tmp.path().string());

  steps.push_back(step64);
  times.push_back(time);
}

void FrameWriter::Impl::finish_hdf5(const std::map<std::string, double>& numeric,
                                    const std::map<std::string, std::string>& text) {
  const hid_t f = file->get();
  const hsize_t count = steps.size();
  write_dataset(f, "/frames/step", H5T_STD_I64LE, H5T_NATIVE_INT64, {count}, steps.data());
  write_dataset(f, "/frames/time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {count}, times.data());

  // A file id stands for its root group, which is where the parameters live.
  for (const auto& [name, value] : numeric)
    write_scalar_attribute(f, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
  if (!text.empty()) {
    // Variable-length UTF-8, so h5py hands scripts a str rather than padded bytes.
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create the string type");
    if (H5Tset_size(type.get(), H5T_VARIABLE) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0)
      fail_hdf5("cannot create the string type");
    for (const auto& [name, value] : text) {
      const char* c_str = value.c_str();
      write_scalar_attribute(f, name, type.get(), type.get(), &c_str);
    }
  }
  file->close("cannot close " + h5_tmp.path().string());
  file.reset();
}

FrameWriter::FrameWriter(const std::string& dir, const Model& model)
    : impl_(std::make_unique<Impl>(dir, model)) {}

FrameWriter::~FrameWriter() {
  if (impl_->state != Impl::State::finished) impl_->abandon();
}

void FrameWriter::write_frame(long step, double time, const std::vector<double>& displacement,
                              const std::vector<double>& velocity,
                              const std::vector<BondForce>& bond_forces) {
  Impl& w = *impl_;
  w.require_open();
  // Checked before anything is written, so a bad frame costs neither the file nor the writer.
  const std::string frame =
      "frame " + std::to_string(w.steps.size()) + " (step " + std::to_string(step) + "): ";
  if (displacement.size() != 3 * w.n)
    throw failed(w.h5_final, frame + "displacement has " + std::to_string(displacement.size()) +
                                 " values, expected 3 per particle = " + std::to_string(3 * w.n));
  if (velocity.size() != 3 * w.n)
    throw failed(w.h5_final, frame + "velocity has " + std::to_string(velocity.size()) +
                                 " values, expected 3 per particle = " + std::to_string(3 * w.n));
  if (bond_forces.size() != w.m)
    throw failed(w.h5_final, frame + "bond_forces has " + std::to_string(bond_forces.size()) +
                                 " entries, expected one per bond = " + std::to_string(w.m));
  // A NaN or infinite Time would make the XDMF collection unplayable.
  if (!std::isfinite(time))
    throw failed(w.h5_final, frame + "time is " + exact(time) + ", not a finite number");

  try {
    const QuietHdf5Errors quiet;
    w.write_frame(step, time, displacement, velocity, bond_forces);
  } catch (const std::exception& e) {
    w.abandon();
    throw failed(w.h5_final, e.what());
  }
}

void FrameWriter::finish(const std::map<std::string, double>& numeric_parameters,
                         const std::map<std::string, std::string>& text_parameters) {
  Impl& w = *impl_;
  w.require_open();
  if (const std::string problem = check_parameters(numeric_parameters, text_parameters);
      !problem.empty())
    throw failed(w.h5_final, problem);

  const auto attempt = [&w](const fs::path& target, const auto& step) {
    try {
      step();
    } catch (const std::exception& e) {
      w.abandon();
      throw failed(target, e.what());
    }
  };
  attempt(w.h5_final, [&] {
    const QuietHdf5Errors quiet;
    w.finish_hdf5(numeric_parameters, text_parameters);
  });
  attempt(w.xdmf_final, [&] {
    w.xdmf_tmp.claim(temp_name(w.h5_final.parent_path(), "result.xdmf"));
    write_text_file(w.xdmf_tmp.path(), xdmf_text(w.n, w.times));
  });
  // Two renames cannot be one atomic step. The .h5 goes first because it is the result; the .xdmf
  // only describes it.
  attempt(w.h5_final, [&] { w.h5_tmp.commit(w.h5_final); });
  attempt(w.xdmf_final, [&] { w.xdmf_tmp.commit(w.xdmf_final); });
  w.state = Impl::State::finished;
}

long FrameWriter::frames() const {
  return static_cast<long>(impl_->steps.size());
}

} // namespace bdem
