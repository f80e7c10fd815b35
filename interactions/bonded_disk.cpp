#include "interactions/bonded_disk.hpp"

#include <algorithm>
#include <memory>

#include "interactions/bonded_disk_dynamics.hpp"
#include "interactions/law_registry.hpp"

namespace bdem {

Eigen::Matrix<double, 3, 6> BondedDiskLaw::kinematics(const BondFrame& f) {
  Eigen::Matrix<double, 3, 6> B;
  for (int k = 0; k < 6; ++k) {
    double q[6] = {0, 0, 0, 0, 0, 0};
    q[k] = 1;
    const BondStrain s = strain(f, q, q + 3);
    B(0, k) = s.normal;
    B(1, k) = s.shear;
    B(2, k) = s.rotation;
  }
  return B;
}

Matrix6 BondedDiskLaw::stiffness(const BondFrame& f) const {
  const auto B = kinematics(f);
  const Eigen::Vector3d D(p_.kn, p_.ks, bending_stiffness(f));
  return B.transpose() * D.asDiagonal() * B;
}

void BondedDiskBonds::tangent(std::size_t k, double* K) const {
  const Matrix6 Kb = law_.stiffness(law_.frame(m_, k));
  std::copy(Kb.data(), Kb.data() + 36, K); // column-major, i's (ux, uy, theta) then j's
}

BondForce BondedDiskBonds::force(std::size_t k, const double* u) const {
  const BondFrame f = law_.frame(m_, k);
  return law_.force(f, BondedDiskLaw::strain(f, u + 3 * m_.bonds.i[k], u + 3 * m_.bonds.j[k]));
}

void BondedDiskBonds::add_internal_force(std::size_t k, const double* u, double* r) const {
  const BondFrame f = law_.frame(m_, k);
  const std::size_t i = m_.bonds.i[k], j = m_.bonds.j[k];
  const BondForce F = law_.force(f, BondedDiskLaw::strain(f, u + 3 * i, u + 3 * j));
  double gi[3], gj[3];
  BondedDiskLaw::internal_forces(f, F, gi, gj);
  for (std::size_t c = 0; c < 3; ++c) {
    r[3 * i + c] += gi[c];
    r[3 * j + c] += gj[c];
  }
}

double BondedDiskBonds::energy(std::size_t k, const double* u) const {
  return law_.energy(law_.frame(m_, k), force(k, u));
}

namespace {
// Rotations carry stiffness unless ks = 0 and dWR = 0 (then only the normal springs act, on the
// translations): only then are they eliminated.
std::uint8_t stiff_components(const BondLawParams& p) {
  return p.ks != 0 || p.dwr != 0 ? 0b111 : 0b011;
}
// With ks = 0 and dWR > 0 the rotations meet only the bending springs, which resist relative
// rotation: a uniform rotation of every disk (the translations held) costs nothing.
std::uint8_t floating_components(const BondLawParams& p) {
  return p.ks == 0 && p.dwr != 0 ? 0b100 : 0;
}
void check(const BondLawParams&) {} // every parameter is the bonded disk's
std::unique_ptr<BondInteraction> bonds(const Model& m) {
  return std::make_unique<BondedDiskBonds>(m);
}
std::unique_ptr<DynamicBonds> dynamics(const Model& m) {
  return std::make_unique<BondedDiskDynamics>(m);
}
} // namespace

const BondLawStyle& bonded_disk_style() {
  static const BondLawStyle style{"bonded_disk",
                                  "Sec. 2.1: normal, shear and bending springs on ux, uy, theta",
                                  DofLayout::disk2d(),
                                  stiff_components,
                                  floating_components,
                                  check,
                                  bonds,
                                  dynamics};
  return style;
}

} // namespace bdem
