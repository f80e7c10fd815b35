#pragma once
// Results of a static solve as HDF5 (for scripts) plus an XDMF description of the same file (so
// ParaView opens the particles with their displacement). Both are staged in the run's OutputSet
// (temporaries in the output folder) and renamed into place with the run's other outputs, so a
// failed run never leaves a half-written file under the final name nor a mix of two runs.
#include <map>
#include <string>
#include <vector>

#include "model/Model.hpp"

namespace bdem {

class OutputSet;

struct StaticOutput {
  const Model* model = nullptr;
  std::vector<double> displacement;   ///< full vector of the model's layout (disks: ux, uy, theta)
  std::vector<BondForce> bond_forces; ///< per bond: normal, shear, moment
  /// Written as attributes of the root group ("parameters" in the file's vocabulary).
  std::map<std::string, double> numeric_parameters;
  std::map<std::string, std::string> text_parameters;
};

/// Writes DIR/result.h5 and DIR/result.xdmf. Layout of result.h5:
///   /particles/position      n x 2 (x, y)
///   /particles/radius        n
///   /bonds/pairs             m x 2, 0-based particle ids (int64)
///   /solution/displacement   n x c, the model's layout (disks: ux, uy, theta; points: ux, uy)
///   /solution/bond_force     m x 3 (normal, shear, moment)
///   /solution/displacement_xyz n x 3 (ux, uy, 0): the vector ParaView draws; its XDMF 3 reader
///                            cannot build one from hyperslabs of /solution/displacement
/// Throws std::runtime_error naming the file on any HDF5 or I/O failure (with the OS reason).
/// PREFIX result.h5 and PREFIX result.xdmf are staged in `set`, committed by its owner.
void write_static_result(OutputSet& set, const StaticOutput& out, const std::string& prefix = "");
/// The same as a set of its own in DIR, committed at once.
void write_static_result(const std::string& dir, const StaticOutput& out);

/// Rename `tmp` to `final` atomically (same folder); throws with both names on failure.
void commit_file(const std::string& tmp, const std::string& final_path);

} // namespace bdem
