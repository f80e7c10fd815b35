#pragma once
// What the static solve says of a stiffness matrix with a negative eigenvalue (an unstable
// model: the DLSM with a shear stiffness so negative that its free surface buckles, Sec. 2.3 and
// docs/dlsm.md), instead of an answer: where the unstable mode lives, by the share of it on the
// specimen's interior, faces, edges and corners, the particle it moves most, and, for a law
// with negative shear stiffness, the ks/kn below which this very model (its packing, its
// supports) loses definiteness, found by bisection on ks.
#include <string>

#include "assembly/DofMap.hpp"
#include "linalg/SymmetricMatrix.hpp"
#include "model/Model.hpp"
#include "solvers/LinearSolver.hpp"
#include "solvers/diagnose_mechanism.hpp"

namespace bdem {

/// Shares of a mode (its squared amplitudes on each particle's unknowns, K's nodes being the
/// particles) by where the particle sits in the box of the particle centres: on no side (interior),
/// on one (a face; in 2D a side), two (an edge; in 2D a corner) or three (a corner). "On a side"
/// is within one mean radius of it: the outer layer of a lattice.
struct ModePlaces {
  double interior = 0, faces = 0, edges = 0, corners = 0;
  long largest = -1; ///< the particle the mode moves most
};
ModePlaces mode_places(const Model& m, const SymmetricMatrix& K, const std::vector<double>& mode);
/// The same with the nodes given as each particle's first unknown (DofMap::node_ptr).
ModePlaces mode_places(const Model& m, const std::vector<long>& node_ptr,
                       const std::vector<double>& mode);

/// The lowest ks/kn for which this model's stiffness (its law with ks = r kn, the same DOFs) is
/// positive definite, by bisection between the law's own (not definite) and 0, to 1e-4 of kn;
/// NaN when K(0) is not definite either or the solver does not refuse indefinite matrices.
/// `solver` is left holding another factor.
double stability_limit(const Model& m, const DofMap& dofs, LinearSolver& solver);

/// The words of both diagnoses (assembled, matrix-free): where the mode lives, the particle it
/// moves most and, for a negative ks, the limit (NaN: not found).
std::string instability_text(const Model& m, const ModePlaces& w, double limit);

/// The static solve's error message for an indefinite K (mech.indefinite).
std::string describe_instability(const Model& m, const DofMap& dofs, const SymmetricMatrix& K,
                                 const Mechanism& mech, LinearSolver& solver);

} // namespace bdem
