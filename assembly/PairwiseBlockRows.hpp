#pragma once
// A sparse stand-in for the DLSM's stiffness, to precondition its matrix-free solve
// (assembly/MatrixFreeStiffness): every bond a pair spring between its two particles only,
//   K_b = kn n n^T + kt (I - n n^T)  (kt: the preconditioner's pairwise shear stiffness),
// plus the wall springs' kn n n^T, over the unknowns of a DofMap, as block rows (one block per
// particle and bonded neighbour: 19 on the cubic lattice's interior, against the hundreds of the
// DLSM's K, whose shear spring reads both ends' clouds). Under a uniform strain the pair spring
// with kt = ks holds what the DLSM's shear spring does (Eq. 27 is (I - n n^T) of the strain's
// action on l n), so the two agree on long waves but for rotations, which a pair spring resists
// and the DLSM does not; kt must be >= 0 (and kn > 0) for the rows to be positive semi-definite.
#include <cstdint>
#include <vector>

#include "assembly/DofMap.hpp"
#include "interactions/wall_spring.hpp"
#include "linalg/BlockRowSource.hpp"
#include "model/Model.hpp"

namespace bdem {

class PairwiseBlockRows final : public BlockRowSource {
public:
  /// Holds on to both: they must outlive it. std::invalid_argument unless the model is 3D with
  /// bond normals, kn > 0 and kt >= 0.
  PairwiseBlockRows(const Model& m, const DofMap& dofs, double kt);

  int block_size() const override { return 3; }
  std::size_t blocks() const override { return ptr_.size() - 1; }
  int degree(std::size_t p) const override { return static_cast<int>(ptr_[p + 1] - ptr_[p]); }
  const std::int32_t* neighbours(std::size_t p) const override { return nbr_.data() + ptr_[p]; }
  bool unknown(std::size_t p, int c) const override { return dofs_.active(p, c); }
  void row(std::size_t p, double* out) const override;

private:
  const Model& m_;
  const DofMap& dofs_;
  double kn_, kt_;
  std::vector<std::int64_t> ptr_; ///< CSR over particles: distinct bonded neighbours, increasing
  std::vector<std::int32_t> nbr_;
  /// Neighbour entry e's bonds: bond_of_[run_[e]] .. bond_of_[run_[e + 1] - 1] (a pair bonded
  /// more than once sums them).
  std::vector<std::int64_t> run_;
  std::vector<std::int32_t> bond_of_;
  std::vector<std::int64_t> wall_ptr_; ///< the wall contacts of each particle
  std::vector<std::int32_t> wall_;
  WallSprings walls_;
};

} // namespace bdem
