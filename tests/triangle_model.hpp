#pragma once
// A bonded triangle lattice of N rows of N disks for tests: bonds where the gap is below
// gap_over_d diameters (0.01: nearest neighbours; 1.01: three shells), kn = 1e9, ks = r kn.
#include "model/Model.hpp"
#include "model/TrianglePacking.hpp"

namespace bdem::test {

inline Model triangle_model(int N, double gap_over_d, double r, double dwr) {
  TrianglePacking t;
  t.n = t.rows = N;
  Model m;
  m.particles = t.build();
  m.bonds = find_bonds(m.particles, gap_over_d * t.diameter);
  m.law.kn = 1e9;
  m.law.ks = r * 1e9;
  m.law.dwr = dwr;
  return m;
}

} // namespace bdem::test
