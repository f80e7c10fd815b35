#pragma once
// Which of each particle's three DOFs (ux, uy, theta) are unknowns of the linear system. DOFs that
// carry no stiffness at all (rotations when ks = 0 and dWR = 0) are eliminated, and pinned DOFs
// (held at zero to remove a rigid mode) are dropped; every other DOF keeps its particle's unknowns
// contiguous, so the matrix has a natural node (particle) block structure.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "model/Partition.hpp"

namespace bdem {

class DofMap {
public:
  DofMap(std::size_t particles, bool rotations);

  /// Hold DOF `component` (0 = ux, 1 = uy, 2 = theta) of `particle` at zero.
  void pin(int particle, int component);

  long size() const { return first_.back(); }
  std::size_t particles() const { return mask_.size(); }
  long first(std::size_t p) const { return first_[p]; }
  int count(std::size_t p) const { return static_cast<int>(first_[p + 1] - first_[p]); }
  /// Index of the unknown for (particle, component), or -1 when it is not an unknown.
  long index(std::size_t p, int component) const;
  bool active(std::size_t p, int component) const { return (mask_[p] >> component) & 1u; }
  bool rotations() const { return rotations_; }
  /// Unknown index -> particle block boundaries (size particles + 1).
  const std::vector<long>& node_ptr() const { return first_; }

  /// Scatter unknowns into a 3n vector (ux, uy, theta per particle), zeros elsewhere.
  std::vector<double> expand(const std::vector<double>& x) const;
  /// Gather a 3n vector into unknowns.
  std::vector<double> restrict_to_unknowns(const std::vector<double>& u) const;

private:
  friend DofMap part_dofs(const DofMap&, const Partition&);
  void renumber();
  std::vector<std::uint8_t> mask_;
  std::vector<long> first_;
  bool rotations_;
};

/// The unknowns of a rank's part (cut_part): each local particle keeps the DOFs its particle has
/// in `whole`, ghosts included (a pinned ghost's column is no unknown either).
DofMap part_dofs(const DofMap& whole, const Partition& part);

} // namespace bdem
