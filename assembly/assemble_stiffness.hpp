#pragma once
// Global stiffness of a model from its interactions (interactions/: the bonds of its law and the
// wall springs): each tuple's tangent block, written straight into the compressed lower triangle.
// The pattern comes from the tuples (all particles of a tuple couple) in O(tuples) and is kept, so
// a sweep that changes only stiffness values refills the same arrays (and a solver can reuse its
// symbolic analysis).
#include <memory>
#include <vector>

#include "assembly/DofMap.hpp"
#include "interactions/Interaction.hpp"
#include "linalg/SymmetricMatrix.hpp"
#include "model/Model.hpp"

namespace bdem {

/// What acts on a model's particles, in assembly order: the bonds under the model's law, then
/// the wall springs. They read the model, which must outlive them.
std::vector<std::unique_ptr<Interaction>> model_interactions(const Model& m);

/// std::invalid_argument naming the interaction and `who` unless its tangent is symmetric: the
/// assemblies that keep one triangle (or hand a symmetric solver the matrix) must not silently
/// use half of a non-symmetric one (assembly/assemble_general.hpp takes it whole).
void require_symmetric(const Interaction& in, const char* who);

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
  void add_block(int p, int q, long slot, const double* Kt, int ld, int row0, int col0);
  const Model& model_;
  const DofMap& dofs_;
  SymmetricMatrix K_;
  /// Per interaction: for each pair (a < b) of each tuple's particles, in tuple order, the
  /// offset of the later particle's rows in the earlier one's columns, below the diagonal.
  std::vector<std::vector<long>> pair_slot_;
};

/// Load from the prescribed wall displacements (the wall springs' pull at u = 0) and the disks'
/// weights (Model::gravity), in unknowns.
std::vector<double> wall_load(const Model& model, const DofMap& dofs);

} // namespace bdem
