#include "io/FilePacking.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "io/Hdf5File.hpp"
#include "io/packing_file_rows.hpp"

namespace bdem {
namespace packing_file {

// --- shared --------------------------------------------------------------------------------------

/// Shortest text that reads back as the same double, so a message names the exact value.
std::string format_double(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc{} ? std::string(buf, end) : std::string("?");
}

std::string centre_text(double x, double y) {
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "(" + std::string at -O3.
  std::string s(1, '(');
  s += format_double(x);
  s += ", ";
  s += format_double(y);
  s += ')';
  return s;
}

/// "(x, y)" or "(x, y, z)" of the `cols` coordinates at c.
std::string position_text(const double* c, std::size_t cols) {
  std::string s(1, '(');
  for (std::size_t k = 0; k < cols; ++k) {
    if (k) s += ", ";
    s += format_double(c[k]);
  }
  s += ')';
  return s;
}

/// Two disks on one centre give a zero-length bond direction, which no later stage can recover
/// from; catching it here lets the message point at the file. A sort keeps it O(n log n).
struct Duplicates {
  std::size_t count = 0;  ///< disks whose centre an earlier disk already has
  std::size_t first = 0;  ///< of the earliest such repeat: the disk it repeats...
  std::size_t second = 0; ///< ... and the repeat itself
};

Duplicates find_duplicates(const Particles& p) {
  // Sorting the centres themselves, not indices into p, keeps the comparisons in cache.
  struct Centre {
    double x, y, z; // z: 0 for disks
    std::size_t i;
  };
  std::vector<Centre> c(p.size());
  for (std::size_t i = 0; i < c.size(); ++i)
    c[i] = {p.x[i], p.y[i], p.is_3d() ? p.z[i] : 0.0, i};
  std::sort(c.begin(), c.end(), [](const Centre& a, const Centre& b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    if (a.z != b.z) return a.z < b.z;
    return a.i < b.i;
  });
  Duplicates d;
  std::size_t group_start = 0;
  for (std::size_t k = 1; k < c.size(); ++k) {
    const Centre& a = c[group_start];
    if (a.x != c[k].x || a.y != c[k].y || a.z != c[k].z) {
      group_start = k;
      continue;
    }
    // Within a group the index order is the file order, so `a` is where the centre first appears.
    if (d.count == 0 || c[k].i < d.second) {
      d.first = a.i;
      d.second = c[k].i;
    }
    ++d.count;
  }
  return d;
}

void check_density(double density) {
  if (!(std::isfinite(density) && density > 0))
    throw std::invalid_argument("packing density must be finite and > 0, got " +
                                format_double(density));
}

bool has_hdf5_name(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".h5" || ext == ".hdf5";
}

/// Opening by hand first gives a missing file the same plain message, CSV or HDF5, rather than
/// whatever the HDF5 library makes of it.
int open_readable(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw PackingFileError(path + ": cannot open (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw PackingFileError(path + ": cannot open (is a directory)");
  }
  return fd;
}

// --- CSV -----------------------------------------------------------------------------------------

std::string slurp(const std::string& path) {
  const int fd = open_readable(path);
  std::string text;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode))
    text.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got == 0) break;
    if (got < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw PackingFileError(path + ": cannot read (" + std::strerror(err) + ")");
    }
    text.append(buf, static_cast<std::size_t>(got));
  }
  ::close(fd);
  return text;
}

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front()))
    s.remove_prefix(1);
  while (!s.empty() && blank(s.back()))
    s.remove_suffix(1);
  return s;
}

enum class Number { ok, not_a_number, out_of_range };

/// from_chars is locale-free and fast, but takes no leading '+', which spreadsheets do write.
Number parse_number(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && (s.front() == '+' || s.front() == '-')) return Number::not_a_number;
  }
  if (s.empty()) return Number::not_a_number;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (ptr != end) return Number::not_a_number;
  if (ec == std::errc::result_out_of_range) return Number::out_of_range;
  return ec == std::errc{} ? Number::ok : Number::not_a_number;
}

/// Quoted for a message; a binary file's bytes or a very long field would make it unreadable.
std::string quote(std::string_view s) {
  constexpr std::size_t max_shown = 40;
  std::string q = "\"";
  for (std::size_t i = 0; i < s.size() && i < max_shown; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    q += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  if (s.size() > max_shown) q += "...";
  return q + "\"";
}

namespace {
constexpr const char* disk_field[3] = {"x", "y", "r"};
constexpr const char* sphere_field[4] = {"x", "y", "z", "r"};
} // namespace

Fields split(std::string_view line) {
  Fields f;
  for (;;) {
    const std::size_t comma = line.find(',');
    if (f.count < max_fields) f.text[f.count] = trim(line.substr(0, comma));
    ++f.count;
    if (comma == std::string_view::npos) return f;
    line.remove_prefix(comma + 1);
  }
}

/// A header names columns: nothing in it reads as a number and nothing starts like one, so a
/// first row such as "1 2 3" (spaces, not commas) is reported, not skipped as a header.
bool is_header(const Fields& f) {
  if (f.count > max_fields) return false;
  for (std::size_t k = 0; k < f.count; ++k) {
    const std::string_view s = f.text[k];
    double ignored = 0;
    if (s.empty() || parse_number(s, ignored) != Number::not_a_number) return false;
    if (std::isdigit(static_cast<unsigned char>(s.front())) || s.front() == '+' ||
        s.front() == '-' || s.front() == '.')
      return false;
  }
  return true;
}

/// Empty when the row is a disk (then in v); otherwise what is wrong with it.
std::string check_row(std::string_view line, const Fields& f, double (&v)[max_fields],
                      std::size_t fields) {
  const char* const* field_name = fields == 4 ? sphere_field : disk_field;
  if (f.count != fields) {
    std::string what =
        (fields == 4 ? "expected 4 fields x, y, z, r, got " : "expected 3 fields x, y, r, got ") +
        std::to_string(f.count);
    if (f.count == 1 && line.find_first_of(" \t;") != std::string_view::npos)
      what += " (fields are separated by commas)";
    return what;
  }
  for (std::size_t k = 0; k < fields; ++k) {
    switch (parse_number(f.text[k], v[k])) {
    case Number::ok:
      break;
    case Number::not_a_number:
      return std::string(field_name[k]) + " is not a number: " + quote(f.text[k]);
    case Number::out_of_range:
      return std::string(field_name[k]) + " is out of the range of a double: " + quote(f.text[k]);
    }
    if (!std::isfinite(v[k]))
      return std::string(field_name[k]) + " is not finite: " + quote(f.text[k]);
  }
  if (!(v[fields - 1] > 0)) return "radius must be > 0, got " + quote(f.text[fields - 1]);
  return {};
}

} // namespace packing_file

namespace {
using namespace packing_file;

Particles read_csv(const std::string& path, double density) {
  const std::string text = slurp(path);
  std::string_view rest = text;
  if (rest.substr(0, 8) == std::string_view("\x89HDF\r\n\x1a\n", 8))
    throw PackingFileError(path + ": this is an HDF5 file; name it *.h5 or *.hdf5 to read it");
  // Spreadsheets on Windows put a byte order mark in front of the header.
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);

  Particles p;
  p.reserve(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1);
  std::vector<std::size_t> line_of; // per disk, for messages about duplicates
  line_of.reserve(p.x.capacity());

  constexpr std::size_t max_listed = 10;
  std::string first_error;
  std::vector<std::size_t> bad_lines; // the first max_listed of them
  std::size_t bad_count = 0;
  bool seen_content = false;
  // Disks (x, y, r) unless the first row holds four fields: spheres (x, y, z, r), a 3D model.
  std::size_t fields = 0;

  for (std::size_t line_no = 1; !rest.empty(); ++line_no) {
    const std::size_t eol = rest.find('\n');
    const std::string_view line = trim(rest.substr(0, eol));
    rest.remove_prefix(eol == std::string_view::npos ? rest.size() : eol + 1);
    if (line.empty() || line.front() == '#') continue;

    const Fields f = split(line);
    const bool first_content = !seen_content;
    seen_content = true;
    if (first_content && is_header(f)) continue;

    if (fields == 0) fields = f.count == 4 ? 4 : 3;
    double v[max_fields] = {};
    if (std::string what = check_row(line, f, v, fields); !what.empty()) {
      if (bad_count == 0) first_error = path + ":" + std::to_string(line_no) + ": " + what;
      if (bad_lines.size() < max_listed) bad_lines.push_back(line_no);
      ++bad_count;
      continue;
    }
    // Once a row is bad the result is thrown away; only the scan for more bad rows goes on.
    if (bad_count == 0) {
      if (fields == 4)
        p.add_sphere(v[0], v[1], v[2], v[3], density);
      else
        p.add(v[0], v[1], v[2], density);
      line_of.push_back(line_no);
    }
  }

  if (bad_count > 1) {
    first_error += "; " + std::to_string(bad_count) + " malformed lines in all (lines ";
    for (std::size_t k = 0; k < bad_lines.size(); ++k)
      first_error += (k ? ", " : "") + std::to_string(bad_lines[k]);
    first_error += bad_count > bad_lines.size() ? ", ...)" : ")";
  }
  if (bad_count > 0) throw PackingFileError(first_error);
  if (p.size() == 0)
    throw PackingFileError(path + (seen_content ? ": no disks, only a header"
                                                : ": no disks (empty, or only comments)"));

  if (const Duplicates d = find_duplicates(p); d.count > 0) {
    std::string what =
        path + ":" + std::to_string(line_of[d.second]) +
        (p.is_3d() ? ": sphere at (" + format_double(p.x[d.second]) + ", " +
                         format_double(p.y[d.second]) + ", " + format_double(p.z[d.second]) + ")"
                   : ": disk at " + centre_text(p.x[d.second], p.y[d.second])) +
        " has the same centre as the disk on line " + std::to_string(line_of[d.first]);
    if (d.count > 1)
      what += "; " + std::to_string(d.count) + " disks in all repeat an earlier centre";
    throw PackingFileError(what);
  }
  return p;
}

// --- HDF5 ----------------------------------------------------------------------------------------

std::string dims_text(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return "a scalar";
  std::string s;
  for (std::size_t k = 0; k < dims.size(); ++k)
    s += (k ? " x " : "") + std::to_string(dims[k]);
  return s;
}

void require_link(hid_t file, const std::string& path, const char* name, const char* kind) {
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0)
    throw PackingFileError(path + ": no " + kind + " " + name +
                           " (expected the particles of a bdem result.h5)");
}

/// All values of dataset `name` as doubles. `expected` describes the wanted shape for the message;
/// `fits` decides whether the dataset's extents have it.
template <class Fits>
std::vector<double> read_doubles(hid_t file, const std::string& path, const char* name,
                                 const std::string& expected, Fits fits) {
  const std::string where = path + ": " + name;
  require_link(file, path, name, "dataset");
  const hdf5::Handle set(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose, where + ": not a dataset");
  const hdf5::Handle type(H5Dget_type(set.get()), H5Tclose, where + ": cannot read its type");
  const H5T_class_t cls = H5Tget_class(type.get());
  // Integers convert exactly enough (a hand-made file may hold them); strings and compounds don't.
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    throw PackingFileError(where + ": expected " + expected + ", got non-numeric data");
  const hdf5::Handle space(H5Dget_space(set.get()), H5Sclose, where + ": cannot read its shape");
  if (H5Sget_simple_extent_type(space.get()) == H5S_NULL)
    throw PackingFileError(where + ": expected " + expected + ", got an empty dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) hdf5::fail(where + ": cannot read its shape");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0)
    hdf5::fail(where + ": cannot read its shape");
  if (!fits(dims))
    throw PackingFileError(where + ": expected " + expected + ", got " + dims_text(dims));

  std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.get())));
  // An empty vector's data() may be null, which H5Dread refuses even for an empty selection.
  if (!values.empty() &&
      H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    hdf5::fail(where + ": cannot read");
  return values;
}

Particles read_hdf5_particles(const std::string& path, double density) {
  const hdf5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                          path + ": cannot open as HDF5");
  require_link(file.get(), path, "/particles", "group");

  // n x 2: disks; n x 3: spheres (a 3D model's result.h5), bonded like the CSV's x, y, z, r rows.
  std::size_t cols = 0;
  const std::vector<double> position = read_doubles(
      file.get(), path, "/particles/position", "n x 2 (disks) or n x 3 (spheres) doubles",
      [&cols](const std::vector<hsize_t>& d) {
        cols = d.size() == 2 ? static_cast<std::size_t>(d[1]) : 0;
        return cols == 2 || cols == 3;
      });
  const std::size_t n = position.size() / cols;
  const std::vector<double> radius =
      read_doubles(file.get(), path, "/particles/radius",
                   std::to_string(n) + " doubles (n, as in /particles/position)",
                   [n](const std::vector<hsize_t>& d) { return d.size() == 1 && d[0] == n; });
  if (n == 0)
    throw PackingFileError(path + (cols == 3 ? ": no spheres" : ": no disks") +
                           " (/particles/position is empty)");

  Particles p;
  p.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double* c = &position[cols * k];
    const double r = radius[k];
    const std::string particle = path + ": particle " + std::to_string(k) + " (0-based)";
    const bool finite =
        std::isfinite(c[0]) && std::isfinite(c[1]) && (cols == 2 || std::isfinite(c[2]));
    if (!finite)
      throw PackingFileError(particle + ": position " + position_text(c, cols) + " is not finite");
    if (!(std::isfinite(r) && r > 0))
      throw PackingFileError(particle + ": radius must be finite and > 0, got " + format_double(r));
    if (cols == 3)
      p.add_sphere(c[0], c[1], c[2], r, density);
    else
      p.add(c[0], c[1], r, density);
  }

  if (const Duplicates d = find_duplicates(p); d.count > 0) {
    const double second[3] = {p.x[d.second], p.y[d.second], p.is_3d() ? p.z[d.second] : 0.0};
    std::string what = path + ": particles " + std::to_string(d.first) + " and " +
                       std::to_string(d.second) + " (0-based) have the same centre " +
                       position_text(second, cols);
    if (d.count > 1)
      what += "; " + std::to_string(d.count) + " particles in all repeat an earlier centre";
    throw PackingFileError(what);
  }
  return p;
}

Particles read_hdf5(const std::string& path, double density) {
  ::close(open_readable(path));
  try {
    const hdf5::QuietErrors quiet;
    return read_hdf5_particles(path, density);
  } catch (const PackingFileError&) {
    throw;
  } catch (const std::runtime_error& e) {
    // hdf5::Handle and hdf5::fail throw plain runtime_errors; to the caller they are the file's
    // fault like any other (their messages already start with the path).
    throw PackingFileError(e.what());
  }
}

} // namespace

Particles read_packing_file(const std::string& path, double density) {
  check_density(density);
  return has_hdf5_name(path) ? read_hdf5(path, density) : read_csv(path, density);
}

} // namespace bdem
