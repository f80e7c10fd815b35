#pragma once
// Which nodes (SymmetricMatrix::node_ptr: the particles of a stiffness matrix) can move without
// deforming anything? Inverse iteration on the unit-diagonal scaled matrix plus sigma*I
// (sigma = 1e-10) amplifies the null space by ~1/sigma over every deforming mode; a Rayleigh
// quotient below 1e-11 confirms the softest mode is a mechanism, and the nodes it moves are the
// ones to name. The solver is left holding a shifted factor.
//
// A matrix that is not even semi-definite (a law with negative shear stiffness whose free
// surface goes unstable, the DLSM's) fails that shifted factorisation: the diagnosis then finds
// the shift sigma* = -lambda_min of the scaled matrix by factorising at growing shifts and
// bisecting, and inverse iteration just above it gives the unstable mode (indefinite = true,
// found = false: nothing can be solved, but it is no mechanism either).
#include <vector>

#include "linalg/SymmetricMatrix.hpp"
#include "solvers/LinearSolver.hpp"

namespace bdem {

struct Mechanism {
  bool found = false;
  std::vector<long> nodes;  ///< the nodes that move in the mechanism mode(s), ascending
  double rayleigh = 0;      ///< Rayleigh quotient of the softest mode of the scaled matrix
  std::vector<double> mode; ///< that mode, unit length, in the scaled unknowns S^-1 x
  /// The matrix has a negative eigenvalue: `mode` and `nodes` are the unstable mode's (its
  /// Rayleigh quotient, negative, in `rayleigh`).
  bool indefinite = false;
};

Mechanism diagnose_mechanism(const SymmetricMatrix& K, LinearSolver& solver);

} // namespace bdem
