#include "model/BondLaw.hpp"

#include <algorithm>

namespace bdem {

BondFrame BondLaw::frame(double nx, double ny, double ri, double rj, double gap) const {
  BondFrame f{nx, ny, ri, rj, p_.dwr * std::min(ri, rj)};
  if (p_.lever == ShearLever::MidGap) {
    f.li += 0.5 * gap;
    f.lj += 0.5 * gap;
  }
  return f;
}

Eigen::Matrix<double, 3, 6> BondLaw::kinematics(const BondFrame& f) {
  Eigen::Matrix<double, 3, 6> B;
  B << -f.nx, -f.ny, 0, f.nx, f.ny, 0,        //
      f.ny, -f.nx, -f.li, -f.ny, f.nx, -f.lj, //
      0, 0, -1, 0, 0, 1;
  return B;
}

BondStrain BondLaw::strain(const BondFrame& f, const double qi[3], const double qj[3]) {
  const double dx = qj[0] - qi[0], dy = qj[1] - qi[1];
  return {dx * f.nx + dy * f.ny, -dx * f.ny + dy * f.nx - f.li * qi[2] - f.lj * qj[2],
          qj[2] - qi[2]};
}

BondForce BondLaw::force(const BondFrame& f, const BondStrain& s) const {
  return {p_.kn * s.normal, p_.ks * s.shear, bending_stiffness(f) * s.rotation};
}

void BondLaw::sub_spring_forces(const BondFrame& f, const BondForce& F, double& plus,
                                double& minus) {
  const double m = f.db > 0 ? F.moment / f.db : 0.0;
  plus = 0.5 * F.normal + m;
  minus = 0.5 * F.normal - m;
}

void BondLaw::internal_forces(const BondFrame& f, const BondForce& F, double gi[3], double gj[3]) {
  const double fx = F.normal * f.nx - F.shear * f.ny; // force along n and t, acting on j's DOFs
  const double fy = F.normal * f.ny + F.shear * f.nx;
  gi[0] = -fx;
  gi[1] = -fy;
  gi[2] = -f.li * F.shear - F.moment;
  gj[0] = fx;
  gj[1] = fy;
  gj[2] = -f.lj * F.shear + F.moment;
}

Matrix6 BondLaw::stiffness(const BondFrame& f) const {
  const auto B = kinematics(f);
  const Eigen::Vector3d D(p_.kn, p_.ks, bending_stiffness(f));
  return B.transpose() * D.asDiagonal() * B;
}

} // namespace bdem
