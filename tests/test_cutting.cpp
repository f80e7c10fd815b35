// The rock-cutting case (paper Sec. 3.4): the cutter cuts, the walls hold the block, the energy
// books close, and chips come off above the depth of cut.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "drivers/CuttingTest.hpp"
#include "drivers/run_cutting.hpp"
#include "io/CaseFile.hpp"
#include "tests/builders.hpp"
#include "tests/hdf5_read.hpp"

using namespace bdem;
using namespace h5read;
namespace fs = std::filesystem;

TEST(Cutting, CutterCutsAndTheWallsHoldTheBlock) {
  const CaseConfig c =
      parse_case(test::rock_case(120, 60) +
                     "ks_ratio = 0.2\ndwr = 0.5\ntensile_strength = 2e6\ncohesion = "
                     "4e6\nfriction_angle = 30.0\n"
                     "[test]\ntype = \"cutting\"\ncut_depth = 10.0\ncut_length = 30.0\n[explicit]\n"
                     "damping = 0.1\nsafety = 0.25\n",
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
  // The surface left lies, on average, no higher than the tip's path plus a largest radius (the
  // cutter took what was above; at ks/kn = 0.2 chips break out deeper); it is rough.
  const auto& cs = j.at("cut_surface");
  EXPECT_GE(cs.at("bins").get<std::size_t>(), 2u);
  EXPECT_GT(cs.at("mean_depth").get<double>(), 10.0 - 4.0) << cs.dump();
  EXPECT_GT(cs.at("rms_roughness").get<double>(), 0);
}

TEST(Cutting, FramesAtSetTimes) {
  // --frame-times: a frame at the first step reaching each time, besides the first and last.
  const CaseConfig c = parse_case(
      test::rock_case(60, 30) +
          "ks_ratio = 0.2\ndwr = 0.5\ntensile_strength = 2e6\n[test]\ntype = \"cutting\"\n"
          "cut_depth = 6.0\ncut_length = 6.0\n[explicit]\nsafety = 0.25\n",
      "cut.toml");
  const fs::path dir =
      fs::temp_directory_path() / ("bdem_frame_times_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ExplicitRunOptions o;
  o.out_dir = dir.string();
  o.frame_times = {0.5, 1.0, 1.0, 2.5}; // two in one step give one frame
  const CuttingRun run = run_cutting_case(c, o);
  ASSERT_GT(run.dt * static_cast<double>(run.steps), 2.5 + run.dt) << "the run ends too soon";
  std::vector<double> times;
  {
    H5 file(H5Fopen((dir / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    ASSERT_TRUE(file.ok());
    times = read_all<double>(file.get(), "/frames/time", H5T_NATIVE_DOUBLE);
  }
  ASSERT_EQ(times.size(), 5u) << "first, 0.5, 1.0, 2.5, last";
  EXPECT_EQ(times.front(), 0.0);
  const double want[] = {0.5, 1.0, 2.5};
  for (int k = 0; k < 3; ++k) {
    EXPECT_GE(times[k + 1], want[k]);
    EXPECT_LT(times[k + 1], want[k] + 1.0001 * run.dt) << "not the first step reaching it";
  }
  EXPECT_NEAR(times.back(), run.dt * static_cast<double>(run.steps), 1e-9);
  // fragments.csv: every fragment, largest first; their disks add up to the model's.
  std::ifstream in(dir / "fragments.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "disks,area,cx,cy,aspect_ratio");
  std::size_t rows = 0, disks = 0;
  double last = INFINITY;
  while (std::getline(in, line)) {
    const std::size_t comma = line.find(',');
    disks += std::stoul(line.substr(0, comma));
    const double area = std::stod(line.substr(comma + 1));
    EXPECT_LE(area, last) << "not largest (by area) first";
    last = area;
    ++rows;
  }
  EXPECT_EQ(rows, run.summary.at("fragments").at("count").get<std::size_t>());
  EXPECT_EQ(disks, run.model.particles.size());
  fs::remove_all(dir);
}

TEST(Cutting, CutSurfaceIsTheTopOfTheIntactBlock) {
  // Disks of radius 1 along x, every 2 m, tops at known heights; the third belongs to a chip.
  Particles p;
  const double ys[] = {9, 8, 20, 7, 9, 6, 9};
  for (int k = 0; k < 7; ++k)
    p.add(1 + 2 * k, ys[k], 1, 2700);
  p.add(15, 12, 1, 2700); // the top of its block, but past the stretch the cut is read over
  const std::vector<int> of = {0, 0, 1, 0, 0, 0, 0, 0};
  CuttingGeometry g;
  g.block = {0, 18, 0, 13};
  // The tip at the block's right face: read to two diameters short of it, x < 14.
  const CutSurface s =
      cut_surface(p, std::vector<double>(3 * p.size(), 0.0), DofLayout::disk2d(), of, g, 18);
  // Bins 2 m wide from 0 to 14: one disk each, the chip's bin (4-6 m) skipped.
  ASSERT_EQ(s.height.size(), 6u);
  const std::vector<double> want = {10, 9, 8, 10, 7, 10};
  EXPECT_EQ(s.height, want);
  double mean = 0, sq = 0;
  for (double h : want)
    mean += h / 6;
  for (double h : want)
    sq += (h - mean) * (h - mean) / 6;
  EXPECT_DOUBLE_EQ(s.mean_depth, 13 - mean);
  EXPECT_DOUBLE_EQ(s.rms_roughness, std::sqrt(sq));
  EXPECT_DOUBLE_EQ(s.peak_to_valley, 3);
}
