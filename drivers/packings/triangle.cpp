// packing.type = "triangle": the paper's regular specimen (model/TrianglePacking), N disks in
// the bottom row, `rows` rows; under mpirun a rank's part is generated with its bonds.
#include <cmath>
#include <stdexcept>

#include "drivers/UcsTest.hpp"
#include "drivers/packings/PackingStyle.hpp"
#include "model/TrianglePacking.hpp"
#include "partition/parts.hpp"

namespace bdem {
namespace {

TrianglePacking triangle(const PackingConfig& p, int rows) {
  TrianglePacking t;
  t.n = p.N;
  t.rows = rows;
  t.diameter = p.diameter;
  t.density = p.density;
  return t;
}

class Triangle final : public PackingStyle {
public:
  std::string name() const override { return "triangle"; }
  Particles build(const PackingConfig& p, int rows) const override {
    return triangle(p, rows).build();
  }
  PackingPiece build_piece(const PackingConfig& p, int rows, Exchange& ex) const override {
    try {
      return triangle(p, rows).build_piece(ex.rank(), ex.ranks());
    } catch (const std::invalid_argument& e) {
      throw CaseError(std::string("packing: ") + e.what());
    }
  }
  double particle_estimate(const PackingConfig& p, int rows) const override {
    const double n = p.N; // rows alternate N and N - 1 disks
    return std::floor(rows / 2.0) * (2 * n - 1) + (rows % 2) * n;
  }
  std::string size_keys() const override { return "packing.N, packing.rows"; }
  double mean_diameter(const PackingConfig& p) const override { return p.diameter; }
  double middle_row_y(const PackingConfig& p, int rows) const override {
    return triangle_measure_row_y(p.diameter, rows);
  }
  std::optional<Model> part_with_bonds(const PackingConfig& p, int rows, double gap, int rank,
                                       int ranks) const override {
    try {
      return lattice_part(triangle(p, rows), gap, rank, ranks);
    } catch (const std::invalid_argument& e) {
      throw CaseError(std::string("packing: ") + e.what());
    }
  }
};

} // namespace

const PackingStyle& triangle_packing_style() {
  static const Triangle style;
  return style;
}

} // namespace bdem
