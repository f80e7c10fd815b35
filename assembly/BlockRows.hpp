#pragma once
// The global stiffness by particle rows, both triangles: for particle p its diagonal block and
// the block K_pq of every bonded neighbour q, computed on demand from the same bond law and wall
// springs as StiffnessAssembler. A backend that keeps its own (distributed) matrix fills each
// rank's rows from this, so the whole matrix never exists in one place and no intermediate copy
// of it is held.
#include <cstdint>
#include <vector>

#include "assembly/DofMap.hpp"
#include "model/Model.hpp"

namespace bdem {

class BlockRowAssembler {
public:
  BlockRowAssembler(const Model& model, const DofMap& dofs);

  /// Unknowns per particle block: 3 (ux, uy, theta), or 2 when rotations are eliminated.
  int block_size() const { return bs_; }
  std::size_t particles() const { return ptr_.size() - 1; }
  /// Bonded neighbours of p in increasing id (p itself is not listed).
  int degree(std::size_t p) const { return static_cast<int>(ptr_[p + 1] - ptr_[p]); }
  const std::int32_t* neighbours(std::size_t p) const { return nbr_.data() + ptr_[p]; }

  /// Block row p, row-major: bs rows of bs * (1 + degree(p)) values, the diagonal block first,
  /// then one block per neighbour in the order of neighbours(p):
  /// out[r * bs * (1 + degree) + k * bs + c] = K(p's DOF r, DOF c of block k).
  /// Rows and columns of DOFs that are not unknowns (pinned, eliminated) are zero.
  void row(std::size_t p, double* out) const;

private:
  const Model& model_;
  const DofMap& dofs_;
  int bs_;
  std::vector<std::int64_t> ptr_;   ///< CSR over particles
  std::vector<std::int32_t> nbr_;   ///< neighbour of each entry
  std::vector<std::uint32_t> bond_; ///< the bond behind each entry
  std::vector<WallContact> walls_;  ///< wall contacts sorted by particle
};

} // namespace bdem
