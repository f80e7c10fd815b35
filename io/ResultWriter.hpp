#pragma once
// Results of a static solve as HDF5 (for scripts) plus an XDMF description of the same file (so
// ParaView opens the particles with their displacement). Both are staged in the run's OutputSet
// (temporaries in the output folder) and renamed into place with the run's other outputs, so a
// failed run never leaves a half-written file under the final name nor a mix of two runs.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "model/Model.hpp"

namespace bdem {

class OutputSet;

/// A finite element field drawn with the particles (`bdem compare`'s reference): its own grid
/// "fem".
struct FemField {
  std::vector<double> points;      ///< x, y, z per node
  std::vector<std::int64_t> cells; ///< nodes_per_element node ids per element (VTK's node order)
  int nodes_per_element = 4;
  std::string topology = "Quadrilateral"; ///< the XDMF TopologyType of those elements
  std::vector<double> displacement;       ///< ux, uy, uz per node
};

struct StaticOutput {
  const Model* model = nullptr;
  std::vector<double> displacement;   ///< full vector of the model's layout (disks: ux, uy, theta)
  std::vector<BondForce> bond_forces; ///< per bond: normal, shear, moment
  /// Written as attributes of the root group ("parameters" in the file's vocabulary).
  std::map<std::string, double> numeric_parameters;
  std::map<std::string, std::string> text_parameters;
  const FemField* fem = nullptr; ///< written as /fem and the grid "fem" when given
};

/// Writes DIR/result.h5 and DIR/result.xdmf (docs/output.md has every dataset and grid). Layout
/// of result.h5:
///   /particles/position      n x 2 (x, y), 3D n x 3
///   /particles/radius        n
///   /bonds/pairs             m x 2, 0-based particle ids (int64)
///   /solution/displacement   n x c, the model's layout (disks: ux, uy, theta; points: ux, uy)
///   /solution/bond_force     m x 3 (normal, shear, moment)
/// and, each a dataset of its own because ParaView's XDMF 3 reader evaluates no hyperslab:
///   /solution/displacement_xyz n x 3 (ux, uy, 0), /solution/rotation n (disks: theta),
///   /solution/bond_normal_force, bond_shear_force m, bond_moment m (disks),
///   /solution/wall_points, wall_displacement (walls x corners) x 3 (a model with walls),
///   /fem/points, /fem/cells, /fem/displacement (with out.fem).
/// result.xdmf: the grids particles, bonds (m > 0), walls (with walls) and fem (with out.fem).
/// Throws std::runtime_error naming the file on any HDF5 or I/O failure (with the OS reason).
/// PREFIX result.h5 and PREFIX result.xdmf are staged in `set`, committed by its owner.
void write_static_result(OutputSet& set, const StaticOutput& out, const std::string& prefix = "");
/// The same as a set of its own in DIR, committed at once.
void write_static_result(const std::string& dir, const StaticOutput& out);

/// Rename `tmp` to `final` atomically (same folder); throws with both names on failure.
void commit_file(const std::string& tmp, const std::string& final_path);

} // namespace bdem
