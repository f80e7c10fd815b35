#pragma once
// What a caller hands a backend that builds its own matrix from block rows
// (LinearSolver::factor_blocks): the rows, how the blocks are numbered and spread over the MPI
// ranks, the operator's near-null space and a key for reusing the structure. The backend decides
// nothing about what the blocks are: the caller computes the ordering, the modes and the key.
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "linalg/BlockRowSource.hpp"

namespace bdem {

/// How the blocks a process describes map onto the rows of the ranks (PETSC_COMM_WORLD).
struct BlockDistribution {
  /// Every rank describes every block (a whole problem held by each): the blocks are numbered in
  /// the order `order` lists them (a permutation of 0 .. blocks - 1; a space-filling curve makes
  /// each run compact), and rank r of P owns the r-th of P contiguous runs. A block is named by
  /// its index.
  static BlockDistribution whole(std::vector<std::int32_t> order) {
    BlockDistribution d;
    d.order = std::move(order);
    return d;
  }
  /// Each rank describes its own blocks, the first `owned` ones, then the blocks its rows couple
  /// to that other ranks own; `global_id` names every local block in the whole problem (an owned
  /// block is owned by one rank only). A rank's blocks are numbered after the lower ranks' ones,
  /// in their local order.
  static BlockDistribution parts(std::size_t owned, std::vector<std::int64_t> global_id) {
    BlockDistribution d;
    d.distributed = true;
    d.owned = owned;
    d.global_id = std::move(global_id);
    return d;
  }

  bool distributed = false;
  std::vector<std::int32_t> order;     ///< whole: the numbering
  std::size_t owned = 0;               ///< parts: this rank's blocks come first
  std::vector<std::int64_t> global_id; ///< parts: each local block's name in the whole problem
};

/// The operator and what the backend's preconditioner and checks need. Passed by value: the
/// backend lets go of the rows, the ordering and the modes once its matrix is filled, before the
/// preconditioner's set-up, where memory peaks.
struct BlockSystem {
  std::unique_ptr<const BlockRowSource> rows;
  BlockDistribution distribution;
  /// Vectors in the unknowns (BlockRowSource::unknown's numbering) that the operator nearly
  /// annihilates: the rigid-body modes for elasticity. The multigrid builds its coarse spaces
  /// from them; a rank's rows are read from its own blocks.
  std::vector<std::vector<double>> near_null_space;
  /// Equal keys promise the same blocks, couplings, unknowns, ordering and near-null space, so
  /// that the backend may keep its structure and refill only the values.
  std::uint64_t structure_key = 0;
};

} // namespace bdem
