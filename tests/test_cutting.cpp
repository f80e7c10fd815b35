// The rock-cutting case (paper Sec. 3.4): the cutter cuts, the walls hold the block, the energy
// books close, and chips come off above the depth of cut.
#include <gtest/gtest.h>

#include <cmath>

#include "cases/CuttingTest.hpp"
#include "cases/run_cutting.hpp"
#include "io/CaseFile.hpp"

using namespace bdem;

TEST(Cutting, CutterCutsAndTheWallsHoldTheBlock) {
  const CaseConfig c = parse_case(
      "[packing]\ntype = \"random\"\nwidth = 120.0\nheight = 60.0\nrmin = 2.0\nrmax = 4.0\n"
      "[bonds]\ntarget_cn = 5.0\nks_ratio = 0.2\ndwr = 0.5\ntensile_strength = 2e6\n"
      "cohesion = 4e6\nfriction_angle = 30.0\n[test]\ntype = \"cutting\"\ncut_depth = 10.0\n"
      "cut_length = 30.0\n[explicit]\ndamping = 0.1\nsafety = 0.25\n",
      "cut.toml");
  const CuttingRun run = run_cutting_case(c, {});
  const auto& j = run.summary;
  EXPECT_EQ(j.at("stopped_by"), "cut_length");
  EXPECT_GT(j.at("cutting").at("mean_force_x").get<double>(), 0) << "the block resists the cut";
  EXPECT_GT(j.at("broken_bonds").get<std::size_t>(), 0u);
  EXPECT_GE(j.at("fragments").at("count").get<std::size_t>(), 2u);
  const auto& e = j.at("energy");
  EXPECT_LT(std::abs(e.at("unaccounted").get<double>()), 0.02 * e.at("wall_work").get<double>())
      << e.dump();
  // The walls hold: no disk has gone through the bottom or the right face, nor below the cut
  // on the left (each within a fraction of its radius, the contacts' overlap).
  const CuttingGeometry g = cutting_geometry(c, run.model.particles);
  const Particles& P = run.model.particles;
  std::size_t above = 0, moved_above = 0;
  for (std::size_t k = 0; k < P.size(); ++k) {
    const double x = P.x[k] + run.u[3 * k], y = P.y[k] + run.u[3 * k + 1], R = P.radius[k];
    EXPECT_GE(y - R, g.block.ymin - 0.2 * R) << "disk " << k << " went through the bottom";
    EXPECT_LE(x + R, g.block.xmax + 0.2 * R) << "disk " << k << " went through the right face";
    if (P.y[k] < g.tip_y - R) {
      EXPECT_GE(x - R, g.block.xmin - 0.2 * R) << "disk " << k << " left through the left face";
    }
    // What the cutter moved far lay above the cut, or in the crushed zone just under its tip
    // (one largest diameter, 8 m).
    if (std::hypot(run.u[3 * k], run.u[3 * k + 1]) > 5) {
      ++moved_above;
      above += P.y[k] + R > g.tip_y - 8;
    }
  }
  EXPECT_GT(moved_above, 0u);
  EXPECT_EQ(above, moved_above) << "a disk well below the depth of cut was carried off";
}
