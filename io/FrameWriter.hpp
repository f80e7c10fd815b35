#pragma once
// Time series of an explicit run as one HDF5 file plus an XDMF temporal collection of it, so
// ParaView plays the run. Frames are appended as the run goes to a temporary staged in the run's
// OutputSet; the files appear under their final names only when the set is committed, so a run
// that fails or is killed never leaves a half-written result.h5 and keeps an earlier one.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "model/Model.hpp"

namespace bdem {

class OutputSet;

/// What a frame shows besides the particles' and bonds' own arrays.
struct FrameScene {
  /// One fragment id per particle (model/Fragments: 0 the largest), written as `fragment`.
  const std::vector<int>* fragment = nullptr;
  /// The planar walls where they are now (an explicit solver's walls()); null: the model's.
  const std::vector<Wall>* walls = nullptr;
};

class FrameWriter {
public:
  /// Opens DIR/.result.h5.tmp-<pid> (creating DIR) and writes the model's fixed data:
  ///   /particles/position n x 2, /particles/radius n, /bonds/pairs m x 2 (int64, 0-based).
  /// The model must outlive the writer.
  FrameWriter(const std::string& dir, const Model& model);
  /// Stages PREFIX result.h5 and (at finish) PREFIX result.xdmf in `set`, whose owner commits them.
  FrameWriter(OutputSet& set, const std::string& prefix, const Model& model);
  ~FrameWriter(); ///< a writer of its own folder removes the temporaries unless finish() succeeded
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  /// Appends frame k (k = 0, 1, ...) as group /frames/<k> with datasets
  ///   displacement n x c (the model's layout: ux, uy, theta for disks, c = 3), velocity n x c
  ///   (vx, vy, omega), bond_force m x 3 (normal, shear, moment)
  /// and attributes step (int64) and time (double) on the group; for result.xdmf (docs/output.md)
  /// also position n x 3 (x + ux, y + uy, 0: where the particles are now), displacement_xyz and
  /// velocity_xyz n x 3, rotation and angular_velocity n (disks), bond_normal_force,
  /// bond_shear_force and bond_moment (disks) m, and with walls wall_points, wall_displacement.
  /// With `broken` (one flag per bond, BondBreak as an int: 0 intact, 1 tension, 2 shear) the
  /// frame also holds bond_broken m (int8); with scene->fragment, fragment n (int32).
  void write_frame(long step, double time, const std::vector<double>& displacement,
                   const std::vector<double>& velocity, const std::vector<BondForce>& bond_forces,
                   const std::vector<BondBreak>* broken = nullptr,
                   const FrameScene* scene = nullptr);

  /// Writes /frames/step (int64) and /frames/time (double) arrays over all frames, the parameters
  /// as attributes of "/", then the XDMF: Temporal collections "particles", "bonds" (m > 0) and
  /// "walls" (with walls), one Uniform grid per frame with its Time, on the particles' current
  /// positions; a writer of its own folder then renames both files to DIR/result.h5 and
  /// DIR/result.xdmf.
  void finish(const std::map<std::string, double>& numeric_parameters,
              const std::map<std::string, std::string>& text_parameters);

  long frames() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace bdem
