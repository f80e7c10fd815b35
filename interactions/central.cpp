// The central-force lattice (bonds.law = "central"): each bond a normal spring kn between two
// points, which carry translations only (2D: ux, uy). No shear, no bending, no rotations: the
// bonded-disk law with ks = 0 and dWR = 0 on the same bonds, whose rotations carry no stiffness
// and are eliminated, is the same model. Its affine (hyper-elastic) theory is the paper's at
// ks = 0: nu = 1/3 on the triangle lattice.
#include <memory>
#include <stdexcept>
#include <string>

#include "interactions/law_registry.hpp"

namespace bdem {
namespace {

class CentralBonds : public BondInteraction {
public:
  explicit CentralBonds(const Model& m) : m_(m), kn_(m.law.kn) {}

  std::string style() const override { return "central"; }
  const DofLayout& layout() const override { return layout_; }
  std::size_t size() const override { return m_.bonds.size(); }
  int max_arity() const override { return 2; }
  int particles(std::size_t k, std::int32_t* ids) const override {
    ids[0] = m_.bonds.i[k];
    ids[1] = m_.bonds.j[k];
    return 2;
  }
  // [A -A; -A A] with A = kn n n^T, on (ux_i, uy_i, ux_j, uy_j).
  void tangent(std::size_t k, double* K) const override {
    const double nx = m_.bonds.nx[k], ny = m_.bonds.ny[k];
    const double a[2][2] = {{kn_ * nx * nx, kn_ * nx * ny}, {kn_ * nx * ny, kn_ * ny * ny}};
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        K[c * 4 + r] = (r < 2) == (c < 2) ? a[r % 2][c % 2] : -a[r % 2][c % 2];
  }
  void add_internal_force(std::size_t k, const double* u, double* r) const override {
    const double f = force(k, u).normal;
    const std::size_t i = 2 * static_cast<std::size_t>(m_.bonds.i[k]);
    const std::size_t j = 2 * static_cast<std::size_t>(m_.bonds.j[k]);
    const double fx = f * m_.bonds.nx[k], fy = f * m_.bonds.ny[k]; // against j's DOFs
    r[i] -= fx, r[i + 1] -= fy;
    r[j] += fx, r[j + 1] += fy;
  }
  double energy(std::size_t k, const double* u) const override {
    const double f = force(k, u).normal;
    return kn_ > 0 ? 0.5 * f * f / kn_ : 0.0;
  }
  // Tension positive: kn times the extension (uj - ui) . n.
  BondForce force(std::size_t k, const double* u) const override {
    const std::size_t i = 2 * static_cast<std::size_t>(m_.bonds.i[k]);
    const std::size_t j = 2 * static_cast<std::size_t>(m_.bonds.j[k]);
    const double extension =
        (u[j] - u[i]) * m_.bonds.nx[k] + (u[j + 1] - u[i + 1]) * m_.bonds.ny[k];
    return {kn_ * extension, 0.0, 0.0};
  }

private:
  const Model& m_;
  double kn_;
  DofLayout layout_ = DofLayout::point2d();
};

std::uint8_t stiff_components(const BondLawParams&) {
  return 0b11;
}
std::uint8_t floating_components(const BondLawParams&) {
  return 0;
}

// The bonded disk's keys have no meaning here: refused, not ignored.
void check(const BondLawParams& p) {
  std::string keys;
  const auto add = [&keys](const char* key) {
    if (!keys.empty()) keys += ", ";
    keys += key;
  };
  if (p.ks != 0) add("bonds.ks_ratio");
  if (p.dwr != 0) add("bonds.dwr");
  if (p.lever != ShearLever::MidGap) add("bonds.shear_lever");
  if (p.tensile_strength < INFINITY) add("bonds.tensile_strength");
  if (p.cohesion < INFINITY) add("bonds.cohesion");
  if (p.friction_angle != 0) add("bonds.friction_angle");
  if (!keys.empty())
    throw std::invalid_argument("bonds.law = \"central\" has normal springs only, no shear, "
                                "bending or strength: leave out " +
                                keys);
}

std::unique_ptr<BondInteraction> bonds(const Model& m) {
  return std::make_unique<CentralBonds>(m);
}

} // namespace

const BondLawStyle& central_style() {
  static const BondLawStyle style{"central",
                                  "normal springs only, on ux, uy: no rotations",
                                  DofLayout::point2d(),
                                  stiff_components,
                                  floating_components,
                                  check,
                                  bonds};
  return style;
}

} // namespace bdem
