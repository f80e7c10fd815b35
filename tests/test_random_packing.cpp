// Random polydisperse packings: dense, barely overlapping, isotropic, reproducible.
#include <gtest/gtest.h>
#include <omp.h>

#include "drivers/build_model.hpp"
#include "drivers/run_case.hpp"
#include "model/RandomPacking.hpp"
#include "tests/ThreadRanks.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

TEST(RandomPacking, DenseIsotropicAndBarelyOverlapping) {
  RandomPacking r;
  r.width = r.height = 800; // about 2,600 disks of mean diameter 15.83 m
  const Particles p = r.build();
  ASSERT_GT(p.size(), 2000u);
  const PackingQuality q = packing_quality(p, r.width, r.height);
  EXPECT_GE(q.fraction, 0.82);
  EXPECT_LT(q.mean_overlap, 0.005);
  EXPECT_LT(q.max_overlap, 0.05);
  EXPECT_LT(q.fabric_anisotropy, 0.05);
  for (std::size_t k = 0; k < p.size(); ++k) { // inside the box, radii in range
    ASSERT_GE(p.radius[k], r.rmin);
    ASSERT_LE(p.radius[k], r.rmax);
    ASSERT_GE(p.x[k] - p.radius[k], -1e-9);
    ASSERT_LE(p.x[k] + p.radius[k], r.width + 1e-9);
  }
}

TEST(RandomPacking, SameSeedSamePackingBitForBit) {
  RandomPacking r;
  r.width = r.height = 400;
  const Particles a = r.build(), b = r.build();
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.radius, b.radius);
  r.seed = 2;
  EXPECT_NE(r.build().x, a.x);
}

TEST(RandomPacking, SameOnOneAndTwoThreads) {
  // The strips swept in parallel share no disk, so the thread count must not show in the result.
  // Big enough (over 20,000 disks) that the sweeps do run in parallel.
  RandomPacking r;
  r.width = r.height = 2300;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Particles a = r.build();
  omp_set_num_threads(2);
  const Particles b = r.build();
  omp_set_num_threads(threads);
  ASSERT_GE(a.size(), 20000u);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.radius, b.radius);
}

// The relaxation shared by ranks moves every disk as one process does: each rank ends with the
// disks of its strips, and together they are the serial packing bit for bit. Boxes wide, tall and
// small enough that some ranks hold one strip, or none.
namespace {
struct Box {
  double w, h;
  std::uint64_t seed;
};
} // namespace

class RanksPacking : public testing::TestWithParam<Box> {};

TEST_P(RanksPacking, SameOnAnyNumberOfRanks) {
  const Box box = GetParam();
  RandomPacking r;
  r.width = box.w;
  r.height = box.h;
  r.seed = box.seed;
  const Particles whole = r.build();
  for (int ranks : {2, 3, 5, 12}) {
    if (ranks == 12 && box.w > 150) continue; // 12 ranks on 5 strips: most hold none
    std::vector<PackingPiece> pieces(ranks);
    test::ThreadRanks::run(ranks, [&](Exchange& ex) { pieces[ex.rank()] = r.build_piece(ex); });
    std::vector<int> seen(whole.size(), 0);
    std::size_t holding = 0;
    for (const PackingPiece& piece : pieces) {
      ASSERT_EQ(piece.total, static_cast<std::int64_t>(whole.size()));
      holding += piece.particles.size() > 0;
      for (std::size_t k = 0; k < piece.particles.size(); ++k) {
        const auto id = static_cast<std::size_t>(piece.id[k]);
        ASSERT_LT(id, whole.size());
        ++seen[id];
        ASSERT_EQ(piece.particles.x[k], whole.x[id])
            << box.w << " x " << box.h << ", " << ranks << " ranks, disk " << id;
        ASSERT_EQ(piece.particles.y[k], whole.y[id]);
        ASSERT_EQ(piece.particles.radius[k], whole.radius[id]);
        ASSERT_EQ(piece.particles.mass[k], whole.mass[id]);
      }
    }
    EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(whole.size()));
    EXPECT_GE(holding, 2u) << "the disks were not shared out";
  }
}

INSTANTIATE_TEST_SUITE_P(RandomPacking, RanksPacking,
                         testing::Values(Box{800, 300, 3}, Box{300, 900, 5}, Box{150, 150, 2}),
                         [](const auto& i) {
                           const std::string box =
                               test::param_name(i.param.w) + "x" + test::param_name(i.param.h);
                           return test::param_name(box, {{"seed", double(i.param.seed)}});
                         });

TEST(RandomPacking, TallBoxIsDenseAndInside) {
  // A box taller than wide is cut into strips along its height.
  RandomPacking r;
  r.width = 300;
  r.height = 1200;
  const Particles p = r.build();
  const PackingQuality q = packing_quality(p, r.width, r.height);
  EXPECT_GE(q.fraction, 0.82);
  EXPECT_LT(q.mean_overlap, 0.005);
  EXPECT_LT(q.max_overlap, 0.05);
  for (std::size_t k = 0; k < p.size(); ++k) {
    ASSERT_GE(p.x[k] - p.radius[k], -1e-9);
    ASSERT_LE(p.x[k] + p.radius[k], r.width + 1e-9);
    ASSERT_GE(p.y[k] - p.radius[k], -1e-9);
    ASSERT_LE(p.y[k] + p.radius[k], r.height + 1e-9);
  }
}

TEST(RandomPacking, TooDenseToUnjamStillSettles) {
  // From about 0.84 on the overlaps cannot all go; the over-relaxation is wound down so that the
  // packing settles instead of being kept agitated. Here the earlier grow-and-relax (omega 1.2)
  // left a mean overlap of 3.6% and a largest of 25%, no wind-down 10% and 57%.
  RandomPacking r;
  r.width = r.height = 400;
  r.fraction = 0.86;
  const Particles p = r.build();
  const PackingQuality q = packing_quality(p, r.width, r.height);
  EXPECT_GE(q.fraction, 0.86);
  EXPECT_LT(q.mean_overlap, 0.05);
  EXPECT_LT(q.max_overlap, 0.3);
}

TEST(RandomPacking, UcsOfARandomSpecimenSolves) {
  // The whole chain on a random packing: bonds by target CN, walls at the disks' bounds,
  // measuring points at the side midpoints, static solve.
  const CaseConfig c = parse_case("[packing]\ntype = \"random\"\nwidth = 500.0\nheight = 500.0\n"
                                  "[bonds]\ntarget_cn = 5.0\nks_ratio = 0.2\n",
                                  "random.toml");
  const StaticRun run = run_static_case(c, "");
  EXPECT_NEAR(run.summary["CN"].get<double>(), 5.0, 0.01);
  EXPECT_LT(run.result.residual, 1e-9);
  EXPECT_GT(run.measures.nu, 0.0);
  EXPECT_LT(run.measures.nu, 0.5);
  EXPECT_GT(run.measures.E, 0.0);
}

TEST(RandomPacking, RattlersAreRemovedOrReported) {
  const std::string text = "[packing]\ntype = \"random\"\nwidth = 400.0\nheight = 400.0\n"
                           "[bonds]\ntarget_cn = 4.0\n";
  const Model m = build_model(parse_case(text, "r.toml"));
  EXPECT_GT(m.rattlers_removed, 0u); // at CN 4 some disks hang on one bond or none
  for (int d : bond_degree(m.particles.size(), m.bonds))
    ASSERT_GE(d, 2);
  try {
    build_model(parse_case(text, "r.toml", {"bonds.rattlers=error"}));
    FAIL() << "rattlers were not reported";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("fewer than 2 bonds"), std::string::npos) << e.what();
  }
}
