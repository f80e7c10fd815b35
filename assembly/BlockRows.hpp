#pragma once
// The global stiffness by particle rows, both triangles: for particle p its diagonal block and
// the block K_pq of every neighbour q (sharing a tuple of an interaction), computed on demand
// from the same interactions' tangents as StiffnessAssembler. A backend that keeps its own
// (distributed) matrix fills each rank's rows from this (linalg/BlockRowSource), so the whole
// matrix never exists in one place and no intermediate copy of it is held. A block is a particle
// of the model (a rank's part: its local particles, owned first), its components the DofMap's.
#include <cstdint>
#include <memory>
#include <vector>

#include "assembly/DofMap.hpp"
#include "interactions/Interaction.hpp"
#include "linalg/BlockRowSource.hpp"
#include "model/Model.hpp"

namespace bdem {

class BlockRowAssembler final : public BlockRowSource {
public:
  /// Holds on to both: they must outlive it.
  BlockRowAssembler(const Model& model, const DofMap& dofs);

  /// Unknowns per particle block (DofMap::block_size): 3 for disks (ux, uy, theta), 2 when
  /// their rotations are eliminated or for points (ux, uy).
  int block_size() const override { return bs_; }
  std::size_t blocks() const override { return ptr_.size() - 1; }
  /// Neighbours of p (particles sharing a tuple with it) in increasing id (p itself is not
  /// listed).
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
  std::vector<int> comp_; ///< the layout component of each of a block's bs_ unknowns
  std::vector<std::unique_ptr<Interaction>> interactions_; ///< model_interactions(model_)
  std::vector<std::int64_t> ptr_;                          ///< CSR over particles
  std::vector<std::int32_t> nbr_;     ///< distinct neighbours (sharing a tuple), increasing
  std::vector<std::int64_t> inc_ptr_; ///< CSR over (interaction, particle)
  std::vector<std::uint32_t> inc_;    ///< the tuples of an interaction a particle is in
};

} // namespace bdem
