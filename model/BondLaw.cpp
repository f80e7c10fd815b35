#include "model/BondLaw.hpp"

namespace bdem {

Eigen::Matrix<double, 3, 6> BondLaw::kinematics(const BondFrame& f) {
  Eigen::Matrix<double, 3, 6> B;
  B << -f.nx, -f.ny, 0, f.nx, f.ny, 0,        //
      f.ny, -f.nx, -f.li, -f.ny, f.nx, -f.lj, //
      0, 0, -1, 0, 0, 1;
  return B;
}

void BondLaw::sub_spring_forces(const BondFrame& f, const BondForce& F, double& plus,
                                double& minus) {
  const double m = f.db > 0 ? F.moment / f.db : 0.0;
  plus = 0.5 * F.normal + m;
  minus = 0.5 * F.normal - m;
}

Matrix6 BondLaw::stiffness(const BondFrame& f) const {
  const auto B = kinematics(f);
  const Eigen::Vector3d D(p_.kn, p_.ks, bending_stiffness(f));
  return B.transpose() * D.asDiagonal() * B;
}

} // namespace bdem
