// packing.type = "cubic": the paper's 3D lattice (Sec. 3.3.1, Cubic-II; model/CubicPacking),
// nx x ny x nz spheres of diameter d at spacing d, bonded to their 6 face and 12 edge-diagonal
// neighbours: the bonds are the lattice's own, not Eq. 12's at a gap. Built whole, also under
// mpirun (each rank then solves its slab: drivers/ucs3d_parts): a rank's piece of it is not
// there yet.
#include <stdexcept>

#include "drivers/packings/PackingStyle.hpp"
#include "model/CubicPacking.hpp"

namespace bdem {
namespace {

CubicPacking cubic(const PackingConfig& p) {
  CubicPacking c;
  c.nx = p.nx;
  c.ny = p.ny;
  c.nz = p.nz;
  c.diameter = p.diameter;
  c.density = p.density;
  return c;
}

class Cubic final : public PackingStyle {
public:
  std::string name() const override { return "cubic"; }
  Particles build(const PackingConfig& p, int) const override {
    try {
      return cubic(p).build();
    } catch (const std::invalid_argument& e) {
      throw CaseError(std::string("packing.nx, packing.ny, packing.nz, packing.diameter: ") +
                      e.what());
    }
  }
  PackingPiece build_piece(const PackingConfig&, int, Exchange&) const override {
    throw CaseError("packing.type = \"cubic\": the 3D lattice is not built by pieces; under "
                    "mpirun every rank builds it whole and solves its slab (drivers/ucs3d_parts)");
  }
  double particle_estimate(const PackingConfig& p, int) const override {
    return static_cast<double>(p.nx) * p.ny * p.nz;
  }
  std::string size_keys() const override { return "packing.nx, packing.ny, packing.nz"; }
  double mean_diameter(const PackingConfig& p) const override { return p.diameter; }
  int dim() const override { return 3; }
  std::optional<Bonds> own_bonds(const PackingConfig& p) const override { return cubic(p).bonds(); }
};

} // namespace

const PackingStyle& cubic_packing_style() {
  static const Cubic style;
  return style;
}

} // namespace bdem
