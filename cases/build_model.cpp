#include "cases/build_model.hpp"

#include "model/TrianglePacking.hpp"

namespace bdem {

Particles build_packing(const PackingConfig& p, int rows) {
  if (p.type == "triangle") {
    TrianglePacking t;
    t.n = p.N;
    t.rows = rows;
    t.diameter = p.diameter;
    t.density = p.density;
    return t.build();
  }
  throw CaseError("packing.type: unknown packing '" + p.type + "'");
}

BondLawParams bond_law_params(const BondsConfig& b) {
  BondLawParams law;
  law.kn = b.kn;
  law.ks = b.ks_ratio * b.kn;
  law.dwr = b.dwr;
  law.lever = b.shear_lever == "radius" ? ShearLever::Radius : ShearLever::MidGap;
  return law;
}

void form_bonds(const CaseConfig& c, Model& m) {
  m.bond_gap = c.dgap();
  if (c.bonds.target_cn) {
    try {
      m.bond_gap = gap_for_contact_number(m.particles, *c.bonds.target_cn).gap;
    } catch (const std::invalid_argument& e) {
      throw CaseError(c.file + ": " + e.what());
    }
  }
  m.bonds = find_bonds(m.particles, m.bond_gap);
}

Model build_model(const CaseConfig& c) {
  Model m;
  m.particles = build_packing(c.packing, c.rows());
  form_bonds(c, m);
  m.law = bond_law_params(c.bonds);
  return m;
}

} // namespace bdem
