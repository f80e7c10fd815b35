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

BondBreak BondLaw::breaks(const BondFrame& f, const BondForce& F, double width) const {
  double plus = 0, minus = 0;
  sub_spring_forces(f, F, plus, minus);
  const double half = 0.5 * width, tau = std::abs(F.shear) / width;
  const double tan_phi = std::tan(p_.friction_angle);
  for (double sub : {plus, minus}) {
    const double sigma = sub / half;
    if (sigma >= p_.tensile_strength) return BondBreak::tension;
    if (tau >= p_.cohesion - sigma * tan_phi) return BondBreak::shear;
  }
  return BondBreak::none;
}

Matrix6 BondLaw::stiffness(const BondFrame& f) const {
  const auto B = kinematics(f);
  const Eigen::Vector3d D(p_.kn, p_.ks, bending_stiffness(f));
  return B.transpose() * D.asDiagonal() * B;
}

} // namespace bdem
