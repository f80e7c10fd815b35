// The block-row assembly (what PETSc fills its matrix from) against the compressed lower triangle
// of StiffnessAssembler, and the Hilbert order that numbers PETSc's block rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "assembly/BlockRows.hpp"
#include "assembly/assemble_stiffness.hpp"
#include "model/spatial_order.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {
// K(i, j) over the unknowns, both triangles, from the lower triangle.
std::map<std::pair<long, long>, double> entries(const SymmetricMatrix& K) {
  std::map<std::pair<long, long>, double> e;
  for (long c = 0; c < K.n; ++c)
    for (long k = K.colptr[c]; k < K.colptr[c + 1]; ++k) {
      e[{K.rowind[k], c}] += K.values[k];
      if (K.rowind[k] != c) e[{c, K.rowind[k]}] += K.values[k];
    }
  return e;
}
} // namespace

// ks/kn = r and dwr: with rotations, and without them (ks = 0, dwr = 0: eliminated).
class BlockRowAssembly : public testing::TestWithParam<std::pair<double, double>> {};

TEST_P(BlockRowAssembly, EqualTheAssembledMatrixWithPinsWallsAndEliminatedRotations) {
  const auto [r, dwr] = GetParam();
  Model m = test::triangle_model(9, 1.01, r, dwr); // three shells: long-range bonds too
  // A bond list out of (i, j) order must give the same rows.
  std::reverse(m.bonds.i.begin(), m.bonds.i.end());
  std::reverse(m.bonds.j.begin(), m.bonds.j.end());
  std::reverse(m.bonds.nx.begin(), m.bonds.nx.end());
  std::reverse(m.bonds.ny.begin(), m.bonds.ny.end());
  std::reverse(m.bonds.length.begin(), m.bonds.length.end());
  std::reverse(m.bonds.gap.begin(), m.bonds.gap.end());
  m.walls = {{"bottom", 0.6, 0.8, -5.0, 2e9, 0, 0}};
  m.wall_contacts = {{0, 0}, {0, 3}, {0, 4}};
  const bool rot = r != 0 || dwr != 0;
  DofMap dofs = test::pinned_dofs(m, rot, {{3, 0}, {7, 1}});
  if (rot) dofs.pin(7, 2);
  StiffnessAssembler a(m, dofs);
  a.assemble();
  const auto want = entries(a.matrix());

  const BlockRowAssembler rows(m, dofs);
  const int bs = rows.block_size();
  ASSERT_EQ(bs, rot ? 3 : 2);
  std::map<std::pair<long, long>, double> got;
  std::vector<double> buf;
  for (std::size_t p = 0; p < m.particles.size(); ++p) {
    const int deg = rows.degree(p), width = bs * (1 + deg);
    EXPECT_TRUE(std::is_sorted(rows.neighbours(p), rows.neighbours(p) + deg));
    buf.assign(bs * width, -1.0);
    rows.row(p, buf.data());
    for (int r = 0; r < bs; ++r)
      for (int k = 0; k <= deg; ++k) {
        const std::size_t q = k == 0 ? p : rows.neighbours(p)[k - 1];
        for (int c = 0; c < bs; ++c) {
          const double v = buf[r * width + k * bs + c];
          const long i = dofs.index(p, r), j = dofs.index(q, c);
          if (i < 0 || j < 0) {
            EXPECT_EQ(v, 0.0) << "a DOF that is not an unknown carries a value";
            continue;
          }
          got[{i, j}] += v;
        }
      }
  }
  double scale = 0;
  for (const auto& [ij, v] : want)
    scale = std::max(scale, std::abs(v));
  std::size_t nonzero = 0;
  for (const auto& [ij, v] : want) {
    const auto it = got.find(ij);
    ASSERT_NE(it, got.end()) << "missing (" << ij.first << ", " << ij.second << ")";
    EXPECT_NEAR(it->second, v, 1e-13 * scale);
    nonzero += v != 0;
  }
  for (const auto& [ij, v] : got) {
    if (!want.count(ij)) {
      EXPECT_EQ(v, 0.0) << "extra (" << ij.first << ", " << ij.second << ")";
    }
  }
  EXPECT_GT(nonzero, 100u);
}

INSTANTIATE_TEST_SUITE_P(BlockRows, BlockRowAssembly,
                         testing::Values(std::pair{0.3, 0.5}, std::pair{0.0, 0.0}),
                         [](const auto& i) {
                           return test::param_name({{"r", i.param.first}, {"dwr", i.param.second}});
                         });

TEST(SpatialOrder, HilbertIndexWalksTheGridInUnitSteps) {
  // The first 4^k positions of the curve fill the 2^k x 2^k corner square, one step at a time.
  const int side = 16;
  std::vector<std::pair<int, int>> at(side * side, {-1, -1});
  for (int x = 0; x < side; ++x)
    for (int y = 0; y < side; ++y) {
      const auto d = hilbert_index(x, y);
      ASSERT_LT(d, static_cast<std::uint32_t>(side * side));
      ASSERT_EQ(at[d].first, -1) << "two cells at position " << d;
      at[d] = {x, y};
    }
  for (int d = 1; d < side * side; ++d)
    EXPECT_EQ(std::abs(at[d].first - at[d - 1].first) + std::abs(at[d].second - at[d - 1].second),
              1)
        << "jump between positions " << d - 1 << " and " << d;
}

TEST(SpatialOrder, HilbertOrderIsAPermutationWhoseHalvesAreCompact) {
  const Model lattice = test::bonded_lattice(test::triangle(64), 0.01);
  const Particles& p = lattice.particles;
  const auto order = hilbert_order(p);
  std::vector<std::int32_t> sorted(order);
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::int32_t> ids(p.size());
  std::iota(ids.begin(), ids.end(), 0);
  EXPECT_EQ(sorted, ids);
  // Bonds cut by splitting the order into 4 runs: about the perimeters of four quadrants
  // (4 boundaries of 32 disks, two or three bonds each), far below what a random split cuts.
  const Bonds& b = lattice.bonds;
  std::vector<int> pos(p.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    pos[order[k]] = static_cast<int>(k);
  const auto part = [&](int id) { return 4 * pos[id] / static_cast<int>(p.size()); };
  std::size_t cut = 0;
  for (std::size_t k = 0; k < b.size(); ++k)
    cut += part(b.i[k]) != part(b.j[k]);
  EXPECT_LT(cut, 400u);
  EXPECT_GT(cut, 100u);
}
