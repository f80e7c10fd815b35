#pragma once
#include "model/Particles.hpp"
#include "model/Partition.hpp"

namespace bdem {

/// The paper's regular triangle specimen (Sec. 3.1, Fig. 3): `rows` rows alternating `n` and n-1
/// disks of diameter d; even rows at x = d/2 + c*d, odd rows at x = d + c*d, row r at
/// y = d/2 + r*d*sqrt(3)/2. The specimen is symmetric about x = W/2 with W = n*d.
struct TrianglePacking {
  int n = 20;           ///< disks in the bottom (even) rows
  int rows = 20;        ///< number of rows
  double diameter = 20; ///< d (m)
  double density = 2700;

  double width() const { return n * diameter; }
  double height() const;
  Particles build() const;
  /// Disks [n rank / ranks, n (rank + 1) / ranks) of build()'s order, without the others.
  PackingPiece build_piece(int rank, int ranks) const;
};

} // namespace bdem
