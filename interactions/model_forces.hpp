#pragma once
// A model's forces from its interactions' actions (not from an assembled matrix): the residual
// that checks a static solve, and the bond forces the outputs write.
#include <vector>

#include "interactions/Interaction.hpp"
#include "model/Model.hpp"

namespace bdem {

/// Adds the internal forces of every tuple of `in` at displacements u into r (full vectors of
/// n values); the DLSM's on the threads, in a fixed order of sums (the same on any number).
void add_internal_forces(const Interaction& in, const double* u, double* r, std::size_t n);

/// Bond forces (normal, shear, moment per bond) for displacements u (a full vector).
std::vector<BondForce> bond_forces(const Model& m, const std::vector<double>& u);

/// Net generalised force on every particle (a full vector): the weights and the wall springs'
/// pull minus the bonds' internal forces, each from its law directly, so it is an independent
/// check of a solve.
std::vector<double> residual_forces(const Model& m, const std::vector<double>& u);

} // namespace bdem
