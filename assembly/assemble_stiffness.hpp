#pragma once
// Global stiffness of a bonded model: bond contributions K_b = B^T D B (model/BondLaw) and the wall
// springs, written straight into the compressed lower triangle. The pattern comes from the bond
// graph in O(bonds) and is kept, so a sweep that changes only stiffness values refills the same
// arrays (and a solver can reuse its symbolic analysis).
#include <vector>

#include "assembly/DofMap.hpp"
#include "linalg/SymmetricMatrix.hpp"
#include "model/Model.hpp"

namespace bdem {

class StiffnessAssembler {
public:
  StiffnessAssembler(const Model& model, const DofMap& dofs);

  /// Fill the values for the model's current bond law and wall stiffnesses.
  void assemble();
  const SymmetricMatrix& matrix() const { return K_; }
  SymmetricMatrix& matrix() { return K_; }

  /// Load from prescribed wall displacements and the weights, in unknowns.
  std::vector<double> wall_load() const;

private:
  void add_block(int p, int q, long slot, const double* Kb, int row0, int col0);
  const Model& model_;
  const DofMap& dofs_;
  SymmetricMatrix K_;
  std::vector<long> bond_slot_; ///< offset of j's rows in particle i's columns, below the diagonal
  std::vector<long> degree_rows_; ///< rows below the diagonal block in each of particle p's columns
};

/// Load from the prescribed wall displacements (the wall springs pulled by them) and the disks'
/// weights (Model::gravity), in unknowns.
std::vector<double> wall_load(const Model& model, const DofMap& dofs);

} // namespace bdem
