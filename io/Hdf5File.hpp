#pragma once
// What the writers of result.h5 / result.xdmf (ResultWriter, FrameWriter) share: owned HDF5 ids and
// quiet error reporting, the dataset and attribute writes, the XDMF elements that describe them,
// the checks run before anything touches the disk, and the temporaries that are synced and renamed
// into place.
#include <hdf5.h>

#include <cstddef>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "model/Model.hpp"

namespace bdem {
namespace hdf5 {

/// Throws std::runtime_error(what), with the innermost message of HDF5's error stack appended in
/// parentheses when there is one, and clears that stack.
[[noreturn]] void fail(const std::string& what);

/// Owns one hid_t, so every exit path closes it.
class Handle {
public:
  using Closer = herr_t (*)(hid_t);
  /// A negative id (the failed call that returned it) throws via fail(what).
  Handle(hid_t id, Closer closer, const std::string& what);
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle();
  hid_t get() const { return id_; }

  /// Closing a file flushes it, so that close can fail and must not go unreported the way the
  /// destructor's would.
  void close(const std::string& what);

private:
  hid_t id_;
  Closer closer_;
};

/// Errors reach the caller through our exception, so HDF5's own printing of its error stack is
/// silenced while one of these lives, and whatever handler the process had comes back after.
class QuietErrors {
public:
  QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  ~QuietErrors();

private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

void create_group(hid_t parent, const std::string& path);

/// Writes `values` (the product of `dims` elements of mem_type) as a new dataset. File types are
/// spelled out (little-endian IEEE / two's complement) so the file reads the same on any machine;
/// the memory types are the native ones HDF5 converts from. Throws "cannot write dataset <path>".
void write_dataset(hid_t parent, const std::string& path, hid_t file_type, hid_t mem_type,
                   const std::vector<hsize_t>& dims, const void* values);

/// Writes one scalar attribute; throws "cannot write <kind> '<name>'".
void write_scalar_attribute(hid_t object, const std::string& name, hid_t file_type, hid_t mem_type,
                            const void* value, const std::string& kind);

/// The model's fixed data, into the existing groups /particles and /bonds of `file`:
///   /particles/position n x 2 (x, y), /particles/radius n, /bonds/pairs m x 2 (int64, 0-based).
void write_model(hid_t file, const Model& model);

/// Each parameter as a scalar attribute of `object` (numbers as doubles, text as variable-length
/// UTF-8); a failure names the parameter as a `kind`.
void write_parameters(hid_t object, const std::map<std::string, double>& numeric,
                      const std::map<std::string, std::string>& text, const std::string& kind);

} // namespace hdf5

/// XDMF elements for ParaView 5.11's XDMF 3 reader, which evaluates only direct HDF references and
/// makes Polyvertex cells only from explicit connectivity. Each writes whole lines, the element's
/// own at `indent` and its children two spaces deeper, with the stream's locale.
namespace xdmf {

/// A Polyvertex topology of n cells, its connectivity 0..n-1 spelled out. (The grids of
/// result.xdmf are io/XdmfGrids.hpp.)
void write_polyvertex_topology(std::ostream& x, const std::string& indent, std::size_t n);

/// The attribute name of a full vector's columns: the layout's component names joined by "_"
/// ("ux_uy_theta" for disks, "ux_uy" for points).
std::string component_names(const DofLayout& layout);

} // namespace xdmf

/// Empty when the model's arrays agree with each other; otherwise what is wrong.
std::string validate_model(const Model& model);

/// Empty when the parameters can be written as attributes; otherwise what is wrong with them.
std::string validate_parameters(const std::map<std::string, double>& numeric,
                                const std::map<std::string, std::string>& text);

/// A temporary that is removed on every path that does not commit it.
class TempFile {
public:
  TempFile() = default;
  explicit TempFile(std::filesystem::path path) : path_(std::move(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() { discard(); }

  void claim(std::filesystem::path path) { path_ = std::move(path); }
  const std::filesystem::path& path() const { return path_; }
  /// Removes the file, ignoring any error, and forgets it.
  void discard() noexcept;
  /// Syncs the file to disk, then renames it to `final_path` (commit_file).
  void commit(const std::filesystem::path& final_path);

private:
  std::filesystem::path path_;
};

/// FOLDER/.NAME.tmp-<pid>: the pid keeps two runs writing into the same folder from clobbering
/// each other's temporary.
std::filesystem::path temp_name(const std::filesystem::path& folder, const std::string& name);

/// Creates or truncates `path` and writes `text` to it; throws naming the file on failure.
void write_text_file(const std::filesystem::path& path, const std::string& text);

// --- a distributed model's result (PartResultWriter.cpp)
// ------------------------------------------

struct StaticOutput;
/// result.h5 of a rank's part (cut_part), written by all ranks together into one file with
/// MPI-IO: collective, every rank calls it with its part. Returns the whole model's bond count.
std::size_t write_part_hdf5(const std::filesystem::path& path, const StaticOutput& out);
/// True on every rank when `ok` is true on every rank (collective).
bool all_ranks_ok(bool ok);
/// Rank 0's `value`, on every rank (collective).
long long rank0_value(long long value);
bool is_rank0();

} // namespace bdem
