#pragma once
// Linear isotropic elasticity on a Mesh, per unit thickness: the constitutive matrix, the global
// stiffness in the solvers' SymmetricMatrix layout and the load of a body force.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "linalg/SymmetricMatrix.hpp"
#include "reference/fem/Mesh.hpp"

namespace bdem::fem {

enum class PlaneCondition { Stress, Strain };

/// E > 0 (finite). nu: plane strain needs -1 < nu < 0.5 (the 3D material's bulk and shear moduli
/// positive); plane stress takes -1 < nu < 1, the range where the 2D sheet's strain energy is
/// positive definite. Plane stress with nu >= 0.5 is no thin plate of a 3D material, but it is
/// the 2D continuum a bonded particle model with such an apparent ratio (Eq. 29) stands for: the
/// same as plane strain with nu / (1 + nu) (Eq. 31).
struct Material {
  double E = 1;
  double nu = 0;
  PlaneCondition plane = PlaneCondition::Stress;
};

/// Throws std::invalid_argument naming the bad value and the allowed range.
void validate(const Material& material);
std::string to_string(PlaneCondition plane);

/// Stress = D strain in Voigt order xx, yy, xy with the engineering shear strain.
/// Plane stress: E / (1 - nu^2) [1 nu 0; nu 1 0; 0 0 (1 - nu)/2]; plane strain:
/// E / ((1 + nu)(1 - 2 nu)) [1 - nu nu 0; nu 1 - nu 0; 0 0 (1 - 2 nu)/2].
Eigen::Matrix3d constitutive_matrix(const Material& material);

/// Stiffness of one element, DOFs (ux, uy) per local node in Element.hpp's order, by the
/// element type's default Gauss rule (2 x 2 for Q4, 3 x 3 for Q8 and Q9).
Eigen::MatrixXd element_stiffness(const Mesh& mesh, const Material& material, long element);

/// The global stiffness over every DOF (2 per node, none eliminated): lower triangle in
/// compressed sparse columns with sorted rows, one solver node per mesh node (node_ptr) at the
/// mesh node's position (node_xy).
SymmetricMatrix assemble_stiffness(const Mesh& mesh, const Material& material);

/// Consistent nodal load of a body force b(x, y) (force per unit area), by the same Gauss rule as
/// the stiffness; size mesh.dofs().
std::vector<double> body_force_load(const Mesh& mesh, const VectorField& body_force);

} // namespace bdem::fem
