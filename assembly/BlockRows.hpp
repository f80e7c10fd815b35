#pragma once
// The global stiffness by particle rows, both triangles: for particle p its diagonal block and
// the block K_pq of every bonded neighbour q, computed on demand from the same bond law and wall
// springs as StiffnessAssembler. A backend that keeps its own (distributed) matrix fills each
// rank's rows from this (linalg/BlockRowSource), so the whole matrix never exists in one place
// and no intermediate copy of it is held. A block is a particle of the model (a rank's part: its
// local particles, owned first), its components the DofMap's (ux, uy[, theta]).
#include <cstdint>
#include <vector>

#include "assembly/DofMap.hpp"
#include "linalg/BlockRowSource.hpp"
#include "model/Model.hpp"

namespace bdem {

class BlockRowAssembler final : public BlockRowSource {
public:
  /// Holds on to both: they must outlive it.
  BlockRowAssembler(const Model& model, const DofMap& dofs);

  /// Unknowns per particle block: 3 (ux, uy, theta), or 2 when rotations are eliminated.
  int block_size() const override { return bs_; }
  std::size_t blocks() const override { return ptr_.size() - 1; }
  /// Bonded neighbours of p in increasing id (p itself is not listed).
  int degree(std::size_t p) const override { return static_cast<int>(ptr_[p + 1] - ptr_[p]); }
  const std::int32_t* neighbours(std::size_t p) const override { return nbr_.data() + ptr_[p]; }
  /// The DofMap's: a pinned or eliminated DOF is none.
  bool unknown(std::size_t p, int c) const override { return dofs_.active(p, c); }

  /// Block row p, row-major: bs rows of bs * (1 + degree(p)) values, the diagonal block first,
  /// then one block per neighbour in the order of neighbours(p):
  /// out[r * bs * (1 + degree) + k * bs + c] = K(p's DOF r, DOF c of block k).
  /// Rows and columns of DOFs that are not unknowns (pinned, eliminated) are zero.
  void row(std::size_t p, double* out) const override;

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
