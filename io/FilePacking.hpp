#pragma once
// Packings users bring: disks from a CSV file or from the particles of a previous result.h5.
#include <stdexcept>
#include <string>

#include "model/Particles.hpp"
#include "model/Partition.hpp"
#include "parallel/Exchange.hpp"

namespace bdem {

/// Bad packing file: the message names the file, the line (CSV) and what is wrong.
struct PackingFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// CSV: one disk per line "x, y, r" (comma separated, optional spaces); an optional header line
/// whose fields are not numbers (e.g. "x,y,r"); blank lines and lines starting with '#' skipped.
/// HDF5 (file name ending in .h5 or .hdf5): /particles/position (n x 2 disks, n x 3 spheres) and
/// /particles/radius (n), as bdem writes them (see io/ResultWriter.hpp).
///
/// Every coordinate must be finite, every radius > 0, and no two disks may share a centre. CSV
/// errors read "PATH:LINE: what", with the count and the first lines of all malformed rows when
/// there are several, so one edit can fix them all. Throws PackingFileError for anything wrong
/// with the file, std::invalid_argument for a density that is not finite and > 0.
Particles read_packing_file(const std::string& path, double density);

/// Collective: this rank's share of the same packing, read by parts: each rank reads and checks
/// the lines that start in its share of a CSV file's bytes (its share of an HDF5 file's rows);
/// ids are the file order, and shared centres are looked for over the ranks' blocks. No rank
/// reads the whole of a good file. A file with anything wrong is then read whole by every rank
/// after all, so that every rank throws read_packing_file's message, word for word.
PackingPiece read_packing_piece(const std::string& path, double density, Exchange& ex);

} // namespace bdem
