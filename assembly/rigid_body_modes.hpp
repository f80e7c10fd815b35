#pragma once
// The near-null space of a free particle system's stiffness: the motions that deform nothing.
// Built here, in one place, from the DOF map and the coordinates, and handed to the solvers
// (the multigrid's coarse spaces) with the matrix.
#include <vector>

#include "assembly/DofMap.hpp"

namespace bdem {

/// The rigid-body motions of a 2D particle system in its unknowns (the DofMap's numbering): the
/// x and y translations and the rotation about (xc, yc), which moves a particle at (x, y) by
/// (-(y - yc), x - xc) and turns it by 1. A particle's DOFs are the first `components` of
/// (ux, uy, theta): 3 for disks, 2 for points without rotation DOFs. DOFs that are not unknowns
/// (pinned, eliminated) are left out. Centring the rotation on the particles keeps it of the
/// size of the translations.
std::vector<std::vector<double>> rigid_body_modes(const std::vector<double>& x,
                                                  const std::vector<double>& y, const DofMap& dofs,
                                                  int components, double xc, double yc);

} // namespace bdem
