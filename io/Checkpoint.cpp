#include "io/Checkpoint.hpp"

#include <hdf5.h>
#include <openssl/evp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "io/Hdf5File.hpp"

namespace bdem {
namespace {

constexpr std::int64_t kFormat = 2;
/// Elements per chunk (1 MiB of doubles): each chunk carries its own Fletcher32 checksum, and a
/// large model's arrays are not one chunk bigger than HDF5's chunk cache.
constexpr hsize_t kChunk = hsize_t{1} << 17;
constexpr std::size_t kHexDigest = 64; ///< SHA-256 in hex

std::string dataset_name(std::string key) {
  std::replace(key.begin(), key.end(), '/', '.');
  return key;
}
std::string key_name(std::string name) {
  std::replace(name.begin(), name.end(), '.', '/');
  return name;
}

/// SHA-256 (OpenSSL) in hex of the values as little-endian bytes, so a checkpoint hashes the
/// same on any machine.
template <class T>
std::string digest(const T* values, std::size_t n) {
  static_assert(std::endian::native == std::endian::little || sizeof(T) == 1,
                "digest: byte-swap the values on a big-endian machine");
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(values, n * sizeof(T), md, &len, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("checkpoint: SHA-256 failed");
  std::string hex;
  for (unsigned int k = 0; k < len; ++k) {
    static const char* d = "0123456789abcdef";
    hex += d[md[k] >> 4];
    hex += d[md[k] & 15];
  }
  return hex;
}
std::string digest(const std::string& text) {
  return digest(text.data(), text.size());
}

/// Every dataset's path, length and digest, and the case's digest, in one text: its digest
/// (content_sha256) ties them together, so a dataset added, removed or renamed, or a digest
/// attribute edited to match rewritten data, is caught too.
class Manifest {
public:
  void add(const std::string& path, std::size_t n, const std::string& sha) {
    lines_[path] = std::to_string(n) + ' ' + sha;
  }
  std::string digest(const std::string& case_sha) const {
    std::string text = "bdem checkpoint format " + std::to_string(kFormat) + "\n";
    for (const auto& [path, line] : lines_) // in path order, however they were visited
      text += path + ' ' + line + '\n';
    return bdem::digest(text + "case " + case_sha + "\n");
  }

private:
  std::map<std::string, std::string> lines_;
};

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

/// A fixed-length ASCII string type of `n` characters, or a negative id when HDF5 refuses.
hid_t string_type(std::size_t n) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  if (type >= 0 && (H5Tset_size(type, n) < 0 || H5Tset_strpad(type, H5T_STR_NULLPAD) < 0)) {
    H5Tclose(type);
    return H5I_INVALID_HID;
  }
  return type;
}

void write_text_attribute(hid_t object, const std::string& name, const std::string& value) {
  const hdf5::Handle type(string_type(value.size()), H5Tclose, "cannot create a string type");
  hdf5::write_scalar_attribute(object, name, type.get(), type.get(), value.data(), "attribute");
}

std::string read_digest_attribute(hid_t object, const std::string& name, const std::string& where) {
  if (H5Aexists(object, name.c_str()) <= 0)
    throw CheckpointError(where + " has no attribute '" + name + "' (its checksum)");
  const std::string what = where + ": attribute '" + name + "' cannot be read";
  const hdf5::Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, what);
  const hdf5::Handle space(H5Aget_space(attr.get()), H5Sclose, what);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) hdf5::fail(what);
  const hdf5::Handle type(string_type(kHexDigest), H5Tclose, what);
  std::string v(kHexDigest, '\0');
  if (H5Aread(attr.get(), type.get(), v.data()) < 0) hdf5::fail(what);
  return v;
}

/// One array as a chunked dataset with HDF5's Fletcher32 filter (which HDF5 verifies on every
/// read) and its SHA-256 as attribute `sha256` (which catches data rewritten through HDF5, whose
/// filter checksum is then valid).
template <class T>
void write_checked(hid_t file, const std::string& path, hid_t file_type, hid_t mem_type,
                   const T* values, std::size_t n, Manifest& manifest) {
  const std::string what = "cannot write dataset " + path;
  const hsize_t dims[1] = {n};
  const hdf5::Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, what);
  const hdf5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, what);
  if (n > 0) {
    // An empty dataset has no data to checksum (and no chunk can be empty); the manifest holds
    // its length.
    const hsize_t chunk[1] = {std::min<hsize_t>(n, kChunk)};
    if (H5Pset_chunk(dcpl.get(), 1, chunk) < 0 || H5Pset_fletcher32(dcpl.get()) < 0)
      hdf5::fail(what + ": the Fletcher32 filter");
  }
  const hdf5::Handle set(
      H5Dcreate2(file, path.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
      H5Dclose, what);
  if (n > 0 && H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0)
    hdf5::fail(what);
  const std::string sha = digest(values, n);
  write_text_attribute(set.get(), "sha256", sha);
  manifest.add(path, n, sha);
}

/// Reads one dataset of `mem_type` values whole and checks it against its `sha256`. A Fletcher32
/// mismatch (bytes changed on disk) fails the read itself.
template <class T>
std::vector<T> read_checked(hid_t file, const std::string& path, hid_t mem_type,
                            Manifest& manifest) {
  const std::string what = "dataset " + path;
  const hdf5::Handle set(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose,
                         what + " cannot be opened");
  const hdf5::Handle space(H5Dget_space(set.get()), H5Sclose, what + ": no size");
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0 || H5Sget_simple_extent_ndims(space.get()) != 1)
    throw CheckpointError(what + " is not a list of values");
  std::vector<T> v(static_cast<std::size_t>(n));
  if (n > 0 && H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    hdf5::fail(what + " cannot be read: its data are damaged");
  const std::string sha = digest(v.data(), v.size());
  if (read_digest_attribute(set.get(), "sha256", what) != sha)
    throw CheckpointError(what + " does not match its checksum (attribute sha256): it was "
                                 "changed after bdem wrote it");
  manifest.add(path, v.size(), sha);
  return v;
}

std::string read_text(hid_t file, const std::string& path, Manifest& manifest) {
  if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0)
    throw CheckpointError("no dataset " + path + " (not a bdem checkpoint)");
  const std::vector<unsigned char> v =
      read_checked<unsigned char>(file, path, H5T_NATIVE_UCHAR, manifest);
  return {v.begin(), v.end()};
}

/// Refuses a file that is not of this format, saying what it is instead.
void check_format(hid_t file) {
  if (H5Aexists(file, "format") <= 0)
    throw CheckpointError("written by an older bdem without checksums (no attribute 'format'): "
                          "it cannot be verified, so it is not resumed; run the case again");
  std::int64_t format = 0;
  const hdf5::Handle attr(H5Aopen(file, "format", H5P_DEFAULT), H5Aclose,
                          "attribute 'format' cannot be read");
  if (H5Aread(attr.get(), H5T_NATIVE_INT64, &format) < 0)
    hdf5::fail("attribute 'format' cannot be read");
  if (format != kFormat)
    throw CheckpointError("attribute 'format' is " + std::to_string(format) +
                          "; this bdem reads checkpoints of format " + std::to_string(kFormat));
}

} // namespace

std::string nonfinite_value(const SavedState& s) {
  for (const auto& [key, v] : s.real) {
    // History rows are what history.csv prints, where an unbalanced ratio with no bond force is
    // infinite; no state is NaN.
    const bool inf_allowed = key == "driver/history";
    for (std::size_t k = 0; k < v.size(); ++k)
      if (std::isnan(v[k]) || (std::isinf(v[k]) && !inf_allowed)) {
        std::ostringstream m;
        m << "'" << key << "' value " << k << " is " << v[k];
        return m.str();
      }
  }
  return {};
}

void write_checkpoint(const std::filesystem::path& dir, const Checkpoint& c) {
  // A state gone non-finite cannot be resumed: keep the previous checkpoint instead. (A failure
  // of the run, not a bad checkpoint to resume: no CheckpointError.)
  if (const std::string bad = nonfinite_value(c.state); !bad.empty())
    throw std::runtime_error((dir / "checkpoint.h5").string() + " not written: " + bad +
                             " (the previous checkpoint is kept)");
  std::filesystem::create_directories(dir);
  TempFile tmp(temp_name(dir, "checkpoint.h5"));
  {
    const hdf5::QuietErrors quiet;
    const std::string what = (dir / "checkpoint.h5").string();
    // HDF5's 1.10 format: the superblock, object headers and chunk indexes carry checksums of
    // their own, so damaged metadata is caught as damaged data is (and a one-chunk dataset needs
    // no B-tree, which keeps a small model's checkpoint small).
    const hdf5::Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, what + ": cannot create");
    if (H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110) < 0)
      hdf5::fail(what + ": cannot create");
    hdf5::Handle file(H5Fcreate(tmp.path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()),
                      H5Fclose, what + ": cannot create");
    hdf5::create_group(file.get(), "/real");
    hdf5::create_group(file.get(), "/integer");
    Manifest manifest;
    for (const auto& [key, v] : c.state.real)
      write_checked(file.get(), "/real/" + dataset_name(key), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                    v.data(), v.size(), manifest);
    for (const auto& [key, v] : c.state.integer)
      write_checked(file.get(), "/integer/" + dataset_name(key), H5T_STD_I64LE, H5T_NATIVE_INT64,
                    v.data(), v.size(), manifest);
    for (const auto& [name, text] :
         {std::pair{"/case_toml", &c.case_toml}, std::pair{"/case_name", &c.case_name},
          std::pair{"/case_file", &c.case_file}})
      write_checked(file.get(), name, H5T_STD_U8LE, H5T_NATIVE_UCHAR, text->data(), text->size(),
                    manifest);
    const std::string case_sha = digest(c.case_toml);
    hdf5::write_scalar_attribute(file.get(), "format", H5T_STD_I64LE, H5T_NATIVE_INT64, &kFormat,
                                 "attribute");
    write_text_attribute(file.get(), "case_sha256", case_sha);
    write_text_attribute(file.get(), "content_sha256", manifest.digest(case_sha));
    file.close(what + ": cannot finish writing");
  }
  tmp.commit(dir / "checkpoint.h5");
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw CheckpointError("no such checkpoint");
  try {
    const hdf5::QuietErrors quiet;
    const hdf5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                            "cannot open as HDF5");
    check_format(file.get());
    Checkpoint c;
    Manifest manifest;
    for (const char* group : {"/real", "/integer"}) {
      if (H5Lexists(file.get(), group, H5P_DEFAULT) <= 0)
        throw CheckpointError(std::string("no group ") + group + " (not a bdem checkpoint)");
      const hdf5::Handle g(H5Gopen2(file.get(), group, H5P_DEFAULT), H5Gclose, group);
      for (const std::string& name : members(g.get(), group)) {
        const std::string p = std::string(group) + "/" + name;
        if (group[1] == 'r')
          c.state.real[key_name(name)] =
              read_checked<double>(file.get(), p, H5T_NATIVE_DOUBLE, manifest);
        else
          c.state.integer[key_name(name)] =
              read_checked<std::int64_t>(file.get(), p, H5T_NATIVE_INT64, manifest);
      }
    }
    c.case_toml = read_text(file.get(), "/case_toml", manifest);
    c.case_name = read_text(file.get(), "/case_name", manifest);
    c.case_file = read_text(file.get(), "/case_file", manifest);
    const std::string case_sha = read_digest_attribute(file.get(), "case_sha256", "the file");
    if (case_sha != digest(c.case_toml))
      throw CheckpointError("the case text /case_toml does not match the case's checksum "
                            "(attribute case_sha256): one of them was changed");
    if (read_digest_attribute(file.get(), "content_sha256", "the file") !=
        manifest.digest(case_sha))
      throw CheckpointError("the datasets do not match the checkpoint's checksum (attribute "
                            "content_sha256): datasets were added, removed or renamed, or the "
                            "checksum was changed");
    if (const std::string bad = nonfinite_value(c.state); !bad.empty())
      throw CheckpointError(bad + ": a checkpoint holds finite values only");
    return c;
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    // HDF5's own refusals (a truncated file, damaged metadata, a Fletcher32 mismatch) are
    // refusals of the checkpoint too.
    throw CheckpointError(e.what());
  }
}

} // namespace bdem
