#include "cases/build_model.hpp"

#include <algorithm>
#include <numbers>
#include <string>

#include "model/FilePacking.hpp"
#include "model/RandomPacking.hpp"
#include "model/TrianglePacking.hpp"

namespace bdem {

namespace {
TrianglePacking triangle_packing(const PackingConfig& p, int rows) {
  TrianglePacking t;
  t.n = p.N;
  t.rows = rows;
  t.diameter = p.diameter;
  t.density = p.density;
  return t;
}

RandomPacking random_packing(const PackingConfig& p) {
  RandomPacking r;
  r.width = p.width;
  r.height = p.height;
  r.rmin = p.rmin;
  r.rmax = p.rmax;
  r.seed = static_cast<std::uint64_t>(p.seed);
  r.density = p.density;
  r.fraction = p.fraction;
  return r;
}

Particles read_packing(const PackingConfig& p) {
  try {
    return read_packing_file(p.file, p.density);
  } catch (const PackingFileError& e) {
    throw CaseError(e.what());
  }
}
} // namespace

Particles build_packing(const PackingConfig& p, int rows) {
  if (p.type == "triangle") return triangle_packing(p, rows).build();
  if (p.type == "random") {
    try {
      return random_packing(p).build();
    } catch (const std::invalid_argument& e) {
      throw CaseError(std::string("packing: ") + e.what());
    }
  }
  if (p.type == "file") return read_packing(p);
  throw CaseError("packing.type: unknown packing '" + p.type + "'");
}

PackingPiece build_piece(const PackingConfig& p, int rows, Exchange& ex) {
  try {
    if (p.type == "triangle") return triangle_packing(p, rows).build_piece(ex.rank(), ex.ranks());
    if (p.type == "random") return random_packing(p).build_piece(ex);
  } catch (const std::invalid_argument& e) {
    throw CaseError(std::string("packing: ") + e.what());
  }
  if (p.type == "file") {
    try {
      return read_packing_piece(p.file, p.density, ex);
    } catch (const PackingFileError& e) {
      throw CaseError(e.what());
    }
  }
  throw CaseError("packing.type: unknown packing '" + p.type + "'");
}

BondLawParams bond_law_params(const BondsConfig& b) {
  BondLawParams law;
  law.kn = b.kn;
  law.ks = b.ks_ratio * b.kn;
  law.dwr = b.dwr;
  law.lever = b.shear_lever == "radius" ? ShearLever::Radius : ShearLever::MidGap;
  if (b.tensile_strength) law.tensile_strength = *b.tensile_strength;
  if (b.cohesion) law.cohesion = *b.cohesion;
  law.friction_angle = b.friction_angle * std::numbers::pi / 180;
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
  connect(c, m);
}

namespace {
// Keeps the particles not listed in `drop` (ascending).
template <class Id>
Particles without(const Particles& p, const std::vector<Id>& drop) {
  Particles kept;
  std::size_t next = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (next < drop.size() && static_cast<std::size_t>(drop[next]) == k) {
      ++next;
      continue;
    }
    kept.copy_from(p, k);
  }
  return kept;
}
} // namespace

void remove_particles(const CaseConfig& c, Model& m, const std::vector<long>& ids) {
  m.particles = without(m.particles, ids);
  if (m.particles.size() < 2) throw CaseError(c.file + ": fewer than 2 particles are left");
  connect(c, m);
}

void connect(const CaseConfig& c, Model& m) {
  m.bonds = find_bonds(m.particles, m.bond_gap);
  // Rattlers: a disk on fewer than two bonds cannot be held (it swings about its one bond, or
  // floats). Removing one can leave a neighbour with too few, hence the repetition.
  for (;;) {
    const std::vector<int> deg = bond_degree(m.particles.size(), m.bonds);
    std::vector<int> loose;
    for (std::size_t k = 0; k < deg.size(); ++k)
      if (deg[k] < 2) loose.push_back(static_cast<int>(k));
    if (loose.empty()) break;
    if (c.bonds.rattlers == "error") {
      std::string ids;
      for (std::size_t k = 0; k < std::min<std::size_t>(10, loose.size()); ++k)
        ids += (k ? ", " : "") + std::to_string(loose[k]);
      throw CaseError(c.file + ": bonds.rattlers = \"error\": " + std::to_string(loose.size()) +
                      " particles have fewer than 2 bonds (first ids: " + ids + ")");
    }
    Particles kept = without(m.particles, loose);
    if (kept.size() < 2) throw CaseError(c.file + ": no particle keeps two bonds at this dGap");
    m.rattlers_removed += loose.size();
    m.particles = std::move(kept);
    m.bonds = find_bonds(m.particles, m.bond_gap);
  }
}

Model build_model(const CaseConfig& c) {
  Model m;
  m.particles = build_packing(c.packing, c.rows());
  form_bonds(c, m);
  m.law = bond_law_params(c.bonds);
  m.gravity = c.loads.gravity;
  return m;
}

} // namespace bdem
