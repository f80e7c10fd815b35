// A packing file read by parts (read_packing_piece): each rank reads its own byte range of a CSV
// file, or its own rows of an HDF5 one, and the ranks check for shared centres over their blocks.
// Only a good file is read this way; anything wrong and every rank reads the file whole after
// all (read_packing_file), so that the message is the one-process message, lines and all, without
// gathering text across the ranks.
#include <fcntl.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "io/FilePacking.hpp"
#include "io/Hdf5File.hpp"
#include "io/packing_file_rows.hpp"
#include "partition/BlockGrid.hpp"
#include "partition/parts.hpp"

namespace bdem {
namespace {
using namespace packing_file;

/// A rank's rows, before the ranks have compared notes.
struct Rows {
  Particles disks;
  bool bad = false;         ///< something is wrong: the whole file will tell what
  bool content = false;     ///< a line that is neither blank nor a comment
  bool header_like = false; ///< ... and the first such line names columns
};

class Descriptor {
public:
  explicit Descriptor(int fd) : fd_(fd) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() { ::close(fd_); }
  int get() const { return fd_; }

private:
  int fd_;
};

/// pread of [begin, end), whole or a throw.
std::string read_range(int fd, off_t begin, off_t end) {
  std::string text(static_cast<std::size_t>(end - begin), '\0');
  for (off_t at = begin; at < end;) {
    const ssize_t got =
        ::pread(fd, text.data() + (at - begin), static_cast<std::size_t>(end - at), at);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) throw std::runtime_error("short read");
    at += got;
  }
  return text;
}

/// Where the first line starting at or after `at` starts (a line starts at 0 and after a '\n').
off_t line_start(int fd, off_t at, off_t size) {
  if (at == 0) return 0;
  char buf[1 << 16];
  for (off_t pos = at - 1; pos < size;) {
    const auto want = static_cast<std::size_t>(std::min<off_t>(sizeof buf, size - pos));
    const ssize_t got = ::pread(fd, buf, want, pos);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) throw std::runtime_error("short read");
    const char* nl =
        static_cast<const char*>(std::memchr(buf, '\n', static_cast<std::size_t>(got)));
    if (nl) return pos + (nl - buf) + 1;
    pos += got;
  }
  return size;
}

/// The rows of the lines that start in this rank's share of the bytes, as read_csv reads them;
/// whether the first content line is a header only the ranks together know.
Rows read_csv_rows(const std::string& path, double density, int rank, int ranks) {
  Rows rows;
  const Descriptor fd(open_readable(path));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw std::runtime_error("fstat");
  const off_t size = st.st_size;
  const auto share = [&](int r) {
    return static_cast<off_t>(static_cast<__int128>(size) * r / ranks);
  };
  const off_t begin = line_start(fd.get(), share(rank), size);
  const off_t end = line_start(fd.get(), share(rank + 1), size);
  if (begin >= end) return rows;
  const std::string text = read_range(fd.get(), begin, end);
  std::string_view rest = text;
  if (begin == 0) {
    if (rest.substr(0, 8) == std::string_view("\x89HDF\r\n\x1a\n", 8)) {
      rows.bad = true;
      return rows;
    }
    if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);
  }
  while (!rest.empty()) {
    const std::size_t eol = rest.find('\n');
    const std::string_view line = trim(rest.substr(0, eol));
    rest.remove_prefix(eol == std::string_view::npos ? rest.size() : eol + 1);
    if (line.empty() || line.front() == '#') continue;
    const Fields f = split(line);
    if (!rows.content) {
      rows.content = true;
      rows.header_like = is_header(f);
      if (rows.header_like) continue;
    }
    double v[max_fields] = {};
    if (!check_row(line, f, v).empty()) {
      rows.bad = true;
      return rows;
    }
    rows.disks.add(v[0], v[1], v[2], density);
  }
  return rows;
}

// The Debian HDF5 build is not thread-safe; the tests run ranks as threads of one process.
std::mutex hdf5_mutex;

/// The extents of dataset `set` if it holds numbers in `rank_wanted` dimensions; throws if not.
std::vector<hsize_t> numeric_dims(hid_t set, int rank_wanted, const std::string& what) {
  const hdf5::Handle type(H5Dget_type(set), H5Tclose, what);
  const H5T_class_t cls = H5Tget_class(type.get());
  const hdf5::Handle space(H5Dget_space(set), H5Sclose, what);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank_wanted), 0);
  if ((cls != H5T_FLOAT && cls != H5T_INTEGER) ||
      H5Sget_simple_extent_type(space.get()) != H5S_SIMPLE ||
      H5Sget_simple_extent_ndims(space.get()) != rank_wanted ||
      H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0)
    throw std::runtime_error(what);
  return dims;
}

/// Rows [n rank / ranks, n (rank + 1) / ranks) of /particles/position and /particles/radius.
Rows read_hdf5_rows(const std::string& path, double density, int rank, int ranks) {
  Rows rows;
  ::close(open_readable(path));
  const std::lock_guard<std::mutex> lock(hdf5_mutex);
  const hdf5::QuietErrors quiet;
  const hdf5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path);
  if (H5Lexists(file.get(), "/particles", H5P_DEFAULT) <= 0 ||
      H5Lexists(file.get(), "/particles/position", H5P_DEFAULT) <= 0 ||
      H5Lexists(file.get(), "/particles/radius", H5P_DEFAULT) <= 0)
    throw std::runtime_error("no particles");
  const hdf5::Handle position(H5Dopen2(file.get(), "/particles/position", H5P_DEFAULT), H5Dclose,
                              path);
  const hdf5::Handle radius(H5Dopen2(file.get(), "/particles/radius", H5P_DEFAULT), H5Dclose, path);
  const std::vector<hsize_t> pd = numeric_dims(position.get(), 2, path);
  const std::vector<hsize_t> rd = numeric_dims(radius.get(), 1, path);
  if (pd[1] != 2 || rd[0] != pd[0] || pd[0] == 0) throw std::runtime_error("shape");
  const hsize_t n = pd[0];
  const hsize_t k0 = n * rank / ranks, k1 = n * (rank + 1) / ranks, m = k1 - k0;
  if (m == 0) return rows;
  const auto read = [&](hid_t set, std::vector<hsize_t> start, std::vector<hsize_t> count,
                        std::vector<double>& out) {
    const hdf5::Handle file_space(H5Dget_space(set), H5Sclose, path);
    if (H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr) < 0)
      throw std::runtime_error("select");
    const hdf5::Handle memory(
        H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose, path);
    out.resize(static_cast<std::size_t>(m * (count.size() == 2 ? 2 : 1)));
    if (H5Dread(set, H5T_NATIVE_DOUBLE, memory.get(), file_space.get(), H5P_DEFAULT, out.data()) <
        0)
      throw std::runtime_error("read");
  };
  std::vector<double> xy, r;
  read(position.get(), {k0, 0}, {m, 2}, xy);
  read(radius.get(), {k0}, {m}, r);
  for (std::size_t k = 0; k < m; ++k) {
    const double x = xy[2 * k], y = xy[2 * k + 1];
    if (!std::isfinite(x) || !std::isfinite(y) || !(std::isfinite(r[k]) && r[k] > 0)) {
      rows.bad = true;
      return rows;
    }
    rows.disks.add(x, y, r[k], density);
  }
  return rows;
}

/// Collective: whether two disks anywhere share a centre. Equal centres have one owner block.
bool any_shared_centre(const PackingPiece& piece, Exchange& ex) {
  const BlockGrid grid = BlockGrid::over(piece_bounds(piece, ex), ex.ranks(), 0);
  const Particles& p = piece.particles;
  std::vector<std::vector<double>> to(ex.ranks());
  for (std::size_t k = 0; k < p.size(); ++k)
    to[grid.owner(p.x[k], p.y[k])].insert(to[grid.owner(p.x[k], p.y[k])].end(), {p.x[k], p.y[k]});
  std::vector<std::pair<double, double>> centres;
  for (const auto& f : ex.alltoallv(to))
    for (std::size_t m = 0; m < f.size(); m += 2)
      centres.emplace_back(f[m], f[m + 1]);
  std::sort(centres.begin(), centres.end());
  const bool shared = std::adjacent_find(centres.begin(), centres.end()) != centres.end();
  return ex.max(shared ? 1.0 : 0.0) > 0;
}

[[noreturn]] void fail_as_one_process(const std::string& path, double density) {
  {
    const std::lock_guard<std::mutex> lock(hdf5_mutex);
    // throws the message a single process gives
    if (read_packing_file(path, density).is_3d())
      throw PackingFileError(path + ": holds spheres (x, y, z, r rows): a 3D packing is read by "
                                    "one process (not under mpirun yet)");
  }
  throw PackingFileError(path + ": read differently by the ranks than by one process (did it " +
                         "change while being read?)");
}

} // namespace

PackingPiece read_packing_piece(const std::string& path, double density, Exchange& ex) {
  check_density(density);
  Rows rows;
  try {
    rows = has_hdf5_name(path) ? read_hdf5_rows(path, density, ex.rank(), ex.ranks())
                               : read_csv_rows(path, density, ex.rank(), ex.ranks());
  } catch (const std::exception&) {
    rows.bad = true;
  }
  // Only the first line with content in the whole file may be a header.
  const std::vector<double> content = ex.allgather(rows.content ? 1 : 0);
  const auto first = std::find(content.begin(), content.end(), 1.0) - content.begin();
  if (rows.header_like && first != ex.rank()) rows.bad = true;
  const std::vector<double> counts = ex.allgather(static_cast<double>(rows.disks.size()));
  double total = 0, before = 0;
  for (int q = 0; q < ex.ranks(); ++q) {
    total += counts[q];
    if (q < ex.rank()) before += counts[q];
  }
  if (ex.max(rows.bad ? 1.0 : 0.0) > 0 || total == 0) fail_as_one_process(path, density);
  PackingPiece piece;
  piece.total = static_cast<std::int64_t>(total);
  piece.particles = std::move(rows.disks);
  for (std::size_t k = 0; k < piece.particles.size(); ++k)
    piece.id.push_back(static_cast<std::int64_t>(before) + static_cast<std::int64_t>(k));
  if (any_shared_centre(piece, ex)) fail_as_one_process(path, density);
  return piece;
}

} // namespace bdem
