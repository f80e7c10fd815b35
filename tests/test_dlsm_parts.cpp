// A rank's part of a DLSM model (partition/ cut_part_layers over a slab of lattice planes,
// lattice_slab): with dlsm_halo_layers (3) bond layers of ghosts its owned rows of K, the matrix-
// free action and the net forces are the whole model's, and with 2 layers they are not (the
// depth interactions/dlsm.hpp states is needed, not only enough); the slabs cover the lattice
// once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

#include "assembly/BlockRows.hpp"
#include "assembly/MatrixFreeStiffness.hpp"
#include "interactions/dlsm.hpp"
#include "interactions/model_forces.hpp"
#include "partition/parts.hpp"
#include "tests/builders.hpp"

using namespace bdem;

namespace {
std::vector<double> random_full(std::size_t n, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  std::vector<double> v(3 * n);
  for (double& x : v)
    x = d(g);
  return v;
}
// K u on full vectors (3 per particle, every component read) from block rows whose blocks have
// all three components unknown.
std::vector<double> rows_times(const BlockRowSource& A, const std::vector<double>& u,
                               std::size_t rows) {
  std::vector<double> y(3 * rows, 0.0), row;
  for (std::size_t p = 0; p < rows; ++p) {
    const int deg = A.degree(p), width = 3 * (1 + deg);
    row.resize(static_cast<std::size_t>(3 * width));
    A.row(p, row.data());
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k <= deg; ++k) {
        const std::size_t q = k == 0 ? p : static_cast<std::size_t>(A.neighbours(p)[k - 1]);
        for (int c = 0; c < 3; ++c)
          y[3 * p + r] += row[r * width + 3 * k + c] * u[3 * q + c];
      }
  }
  return y;
}
// The largest difference on the owned particles between a part's values and the whole's, over
// the whole's largest value.
double owned_mismatch(const Model& part, const std::vector<double>& on_part,
                      const std::vector<double>& on_whole) {
  double diff = 0, scale = 0;
  for (double v : on_whole)
    scale = std::max(scale, std::abs(v));
  for (std::size_t p = 0; p < part.part.owned; ++p)
    for (int c = 0; c < 3; ++c) {
      const auto g = static_cast<std::size_t>(part.part.global_id[p]);
      diff = std::max(diff, std::abs(on_part[3 * p + c] - on_whole[3 * g + c]));
    }
  return diff / scale;
}
std::vector<double> restrict_to(const Model& part, const std::vector<double>& whole) {
  std::vector<double> u(3 * part.particles.size());
  for (std::size_t p = 0; p < part.particles.size(); ++p)
    for (int c = 0; c < 3; ++c)
      u[3 * p + c] = whole[3 * static_cast<std::size_t>(part.part.global_id[p]) + c];
  return u;
}
} // namespace

TEST(DlsmParts, SlabsCoverTheLatticeOnceInWholePlanes) {
  const Model m = test::cubic_dlsm_model(4, 7, 3, 0.2);
  for (int ranks : {1, 2, 3, 7}) {
    std::vector<int> owner(m.particles.size(), -1);
    for (int r = 0; r < ranks; ++r)
      for (std::int32_t p : lattice_slab(m.particles, r, ranks)) {
        EXPECT_EQ(owner[p], -1) << "particle " << p << " owned twice";
        owner[p] = r;
      }
    for (std::size_t p = 0; p < owner.size(); ++p) {
      ASSERT_GE(owner[p], 0) << "particle " << p << " owned by no rank of " << ranks;
      // y is the longest axis (7 planes, id = ix + 4 (iy + 7 iz)): a plane is one rank's, the
      // owner of its particle (0, iy, 0).
      EXPECT_EQ(owner[p], owner[4 * (p / 4 % 7)]) << "particle " << p;
    }
  }
  EXPECT_THROW(lattice_slab(m.particles, 0, 8), std::invalid_argument); // 7 planes along y
}

// Each rank's part of a 5 x 7 x 4 block between the UCS platens, 2 and 3 ranks, both signs of ks.
TEST(DlsmParts, ThreeLayersGiveTheWholeRowsActionAndForcesTwoDoNot) {
  for (const double r : {0.2, -0.2}) {
    Model m = test::cubic_dlsm_model(5, 7, 4, r);
    test::add_ucs_walls(m, m.law.kn, -0.01, 1e-6);
    const DofMap all = model_unknowns(m); // every component free, so rows read every column
    const BlockRowAssembler whole_rows(m, all);
    const MatrixFreeStiffness whole_op(m, all);
    const std::vector<double> u = random_full(m.particles.size(), 7);
    const std::vector<double> Ku = rows_times(whole_rows, u, m.particles.size());
    std::vector<double> Ku_free(u.size());
    whole_op.apply_full(u.data(), Ku_free.data());
    const std::vector<double> net = residual_forces(m, u);
    double worst_short = 0;
    for (int ranks : {2, 3})
      for (int rank = 0; rank < ranks; ++rank) {
        const auto mine = lattice_slab(m.particles, rank, ranks);
        const Model part = cut_part_layers(m, mine, dlsm_halo_layers, rank, ranks);
        ASSERT_EQ(part.part.owned, mine.size());
        const DofMap pd = part_dofs(all, part.part);
        const std::vector<double> pu = restrict_to(part, u);
        const BlockRowAssembler rows(part, pd);
        EXPECT_LT(owned_mismatch(part, rows_times(rows, pu, part.part.owned), Ku), 1e-13)
            << "rows, ks/kn " << r << ", rank " << rank << " of " << ranks;
        const MatrixFreeStiffness op(part, pd);
        std::vector<double> y(pu.size());
        op.apply_full(pu.data(), y.data());
        EXPECT_LT(owned_mismatch(part, y, Ku_free), 1e-13) << "action, rank " << rank;
        EXPECT_LT(owned_mismatch(part, residual_forces(part, pu), net), 1e-13)
            << "net forces, rank " << rank;
        // Two layers: refused by the law, and (told it has three) wrong on owned rows.
        Model shallow = cut_part_layers(m, mine, 2, rank, ranks);
        EXPECT_THROW(BlockRowAssembler(shallow, part_dofs(all, shallow.part)),
                     std::invalid_argument);
        shallow.part.halo_layers = dlsm_halo_layers;
        const DofMap sd = part_dofs(all, shallow.part);
        const BlockRowAssembler short_rows(shallow, sd);
        worst_short = std::max(
            worst_short,
            owned_mismatch(
                shallow, rows_times(short_rows, restrict_to(shallow, u), shallow.part.owned), Ku));
      }
    // Particles of the slab's face see the bonds whose clouds two layers leave short.
    std::printf("ks/kn %.1f: largest owned-row error with 2 layers of ghosts %.3e (of max |K u|)\n",
                r, worst_short);
    EXPECT_GT(worst_short, 1e-3) << "ks/kn " << r;
  }
}
