#pragma once
// Which of each particle's DOFs (the components of the model's DofLayout: ux, uy, theta for 2D
// disks, ux, uy for points) are unknowns of the linear system. DOFs that carry no stiffness at all
// (the disks' rotations when ks = 0 and dWR = 0) are eliminated, and pinned DOFs (held at zero to
// remove a rigid mode) are dropped; every other DOF keeps its particle's unknowns contiguous, so
// the matrix has a natural node (particle) block structure.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "model/DofLayout.hpp"
#include "model/Partition.hpp"

namespace bdem {

class DofMap {
public:
  /// `particles` particles of `layout`, the components in `mask` (bit c: component c) unknowns.
  DofMap(std::size_t particles, const DofLayout& layout, std::uint8_t mask);
  /// 2D disks (ux, uy, theta), their rotations unknowns or not.
  DofMap(std::size_t particles, bool rotations);

  /// Hold DOF `component` (of the layout: 0 = ux, 1 = uy, 2 = theta for disks) of `particle` at
  /// zero.
  void pin(int particle, int component);

  long size() const { return first_.back(); }
  std::size_t particles() const { return mask_.size(); }
  const DofLayout& layout() const { return layout_; }
  /// Values per particle in a full vector (the layout's components, unknowns or not).
  int components() const { return layout_.components; }
  long first(std::size_t p) const { return first_[p]; }
  int count(std::size_t p) const { return static_cast<int>(first_[p + 1] - first_[p]); }
  /// Index of the unknown for (particle, component), or -1 when it is not an unknown.
  long index(std::size_t p, int component) const;
  bool active(std::size_t p, int component) const { return (mask_[p] >> component) & 1u; }
  /// Whether rotations are unknowns (a disk's block of three rather than two).
  bool rotations() const { return rotations_; }
  /// The components that are unknowns before any pin (bit c: component c): those that carry
  /// stiffness.
  std::uint8_t unknown_components() const { return unknown_; }
  /// Unknowns per particle before any pin.
  int block_size() const;
  /// Unknown index -> particle block boundaries (size particles + 1).
  const std::vector<long>& node_ptr() const { return first_; }

  /// Scatter unknowns into a full vector (components() per particle), zeros elsewhere.
  std::vector<double> expand(const std::vector<double>& x) const;
  /// Gather a full vector into unknowns.
  std::vector<double> restrict_to_unknowns(const std::vector<double>& u) const;

private:
  friend DofMap part_dofs(const DofMap&, const Partition&);
  void renumber();
  DofLayout layout_;
  std::uint8_t unknown_; ///< the components that are unknowns before any pin
  std::vector<std::uint8_t> mask_;
  std::vector<long> first_;
  bool rotations_;
};

/// The unknowns of a rank's part (cut_part): each local particle keeps the DOFs its particle has
/// in `whole`, ghosts included (a pinned ghost's column is no unknown either).
DofMap part_dofs(const DofMap& whole, const Partition& part);

} // namespace bdem
