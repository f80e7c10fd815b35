#pragma once
// What reading a packing file whole (FilePacking.cpp) and by parts (FilePackingPiece.cpp) share:
// opening it, and reading one CSV row as read_packing_file documents.
#include <cstddef>
#include <string>
#include <string_view>

namespace bdem::packing_file {

/// Throws std::invalid_argument unless the density is finite and > 0.
void check_density(double density);
/// A name ending in .h5 or .hdf5 (any case) is read as HDF5.
bool has_hdf5_name(const std::string& path);
/// An open descriptor, or PackingFileError naming the file and why not.
int open_readable(const std::string& path);

std::string_view trim(std::string_view s);

constexpr std::size_t max_fields = 4; ///< x, y, r of a disk; x, y, z, r of a sphere
struct Fields {
  std::string_view text[max_fields];
  std::size_t count = 0; ///< all fields on the line, also those beyond max_fields
};
Fields split(std::string_view line);
/// A header names columns: nothing in it reads as a number and nothing starts like one.
bool is_header(const Fields& f);
/// Empty when the row is a disk (fields = 3: x, y, r) or a sphere (4: x, y, z, r), then in v;
/// otherwise what is wrong with it.
std::string check_row(std::string_view line, const Fields& f, double (&v)[max_fields],
                      std::size_t fields = 3);

} // namespace bdem::packing_file
