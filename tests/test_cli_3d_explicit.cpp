// The explicit DLSM through the command line: `bdem explicit` on a 3D UCS comes to rest at the
// static solve's readings (the static solve of the same case, an independent solver), with 3D
// frames in result.h5; `bdem resume` of its checkpoint ends bit for bit where the uninterrupted
// run ended; `bdem crosscheck` agrees in both planes and at a negative ks/kn; and a block below
// its ks/kn stability limit stops with the cause named instead of blowing up.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/hdf5_read.hpp"
#include "tests/run_bdem.hpp"

namespace fs = std::filesystem;

#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)

namespace {

std::string block_case(int nx, int ny, int nz, double r) {
  return "[packing]\ntype = \"cubic\"\nnx = " + std::to_string(nx) +
         "\nny = " + std::to_string(ny) + "\nnz = " + std::to_string(nz) +
         "\ndiameter = 20\n[bonds]\nlaw = \"dlsm\"\nkn = 1e9\nks_ratio = " + std::to_string(r) +
         "\n[test]\ntype = \"ucs\"\ndisplacement = 0.01\n";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Cli3dExplicit : public h5read::ScratchFolderTest {
protected:
  Cli3dExplicit() : ScratchFolderTest("bdem_cli3dx_") {}
  fs::path write_case(const std::string& name, const std::string& text) {
    const fs::path p = base_ / (name + ".toml");
    std::ofstream(p) << text;
    return p;
  }
  // `bdem COMMAND CASE --out DIR ARGS`: its summary.json (null when there is none).
  nlohmann::json run(const std::string& command, const fs::path& c, const fs::path& out,
                     const std::string& args = "", int status = 0) {
    const std::string quiet = command == "static" ? "" : " --quiet";
    const bdem_test::CliRun r = bdem_test::run_bdem(command + " " + c.string() + quiet + " --out " +
                                                    out.string() + " " + args);
    EXPECT_EQ(r.status, status) << r.output;
    output_ = r.output;
    std::ifstream in(out / "summary.json");
    if (!in) return {};
    return nlohmann::json::parse(in);
  }
  std::string output_;
};

// bdem explicit against bdem static on the same 4 x 6 x 4 block, both planes: the readings at
// rest are the static ones (to the cross-check's tolerances and better), the frames are 3D.
TEST_F(Cli3dExplicit, ExplicitUcsComesToRestAtTheStaticReadings) {
  const fs::path c = write_case("block", block_case(4, 6, 4, 0.2));
  for (const std::string plane : {"stress", "strain"}) {
    const std::string set = "--set test.plane=" + plane;
    const nlohmann::json st = run("static", c, base_ / ("static_" + plane), set);
    const nlohmann::json ex = run("explicit", c, base_ / ("explicit_" + plane), set);
    ASSERT_FALSE(st.is_null());
    ASSERT_FALSE(ex.is_null());
    EXPECT_EQ(ex["dimension"], 3);
    EXPECT_EQ(ex["solver"], "explicit");
    EXPECT_TRUE(ex["converged"].get<bool>());
    EXPECT_EQ(ex["plane"], plane);
    EXPECT_GT(ex["critical_dt"].get<double>(), ex["dt"].get<double>());
    for (const char* k : {"nu", "nu_fit", "nu_fit_z"})
      EXPECT_NEAR(ex[k].get<double>(), st[k].get<double>(), 2e-4) << plane << " " << k;
    for (const char* k : {"E", "E_fit", "E_internal", "top_wall_force"})
      EXPECT_NEAR(ex[k].get<double>() / st[k].get<double>(), 1, 1e-3) << plane << " " << k;
    EXPECT_EQ(ex["affine_theory"], st["affine_theory"]);
    // The energy books close: the platen's work went into the springs and the damping.
    EXPECT_LT(std::abs(ex["energy"]["unaccounted"].get<double>()),
              1e-6 * ex["energy"]["wall_work"].get<double>());
    const fs::path h5 = base_ / ("explicit_" + plane) / "result.h5";
    const h5read::H5 f(H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    ASSERT_TRUE(f.ok()) << h5;
    EXPECT_EQ(h5read::dims_of(f.get(), "/particles/position"), (std::vector<hsize_t>{96, 3}));
    EXPECT_EQ(h5read::dims_of(f.get(), "/frames/0/displacement"), (std::vector<hsize_t>{96, 3}));
    EXPECT_HAS(slurp(base_ / ("explicit_" + plane) / "history.csv"), "nu_fit");
  }
}

// A run stopped by explicit.max_steps after its checkpoints, its outputs removed, then resumed
// from the last checkpoint: it ends where the same run without checkpoints ended, history and
// summary to the last digit (ks/kn = -0.2, plane stress).
TEST_F(Cli3dExplicit, ResumeEndsBitForBitWhereTheRunEnded) {
  const fs::path c = write_case("resume", block_case(4, 6, 4, -0.2));
  const nlohmann::json full = run("explicit", c, base_ / "whole");
  ASSERT_FALSE(full.is_null());
  const long steps = full["steps"].get<long>();
  ASSERT_GT(steps, 600);
  const std::string stop = "--set explicit.max_steps=" + std::to_string(steps - 150);
  const fs::path cut = base_ / "cut", straight = base_ / "straight";
  run("explicit", c, straight, stop, 4);
  run("explicit", c, cut, stop + " --checkpoint-every 200", 4);
  ASSERT_TRUE(fs::exists(cut / "checkpoint.h5"));
  fs::remove_all(cut / "partial");
  const bdem_test::CliRun again = bdem_test::run_bdem("resume " + cut.string() + " --quiet");
  EXPECT_EQ(again.status, 4) << again.output;
  EXPECT_HAS(again.output, "resumed at step " + std::to_string((steps - 150) / 200 * 200));
  const std::string history = slurp(cut / "partial" / "history.csv");
  ASSERT_FALSE(history.empty());
  EXPECT_EQ(history, slurp(straight / "partial" / "history.csv"));
  // The summaries are the same but for the run's wall-clock seconds.
  const auto without_seconds = [](const fs::path& p) {
    nlohmann::json j = nlohmann::json::parse(slurp(p));
    j.erase("seconds");
    return j.dump(1);
  };
  EXPECT_EQ(without_seconds(cut / "partial" / "summary.json"),
            without_seconds(straight / "partial" / "summary.json"));
}

// bdem crosscheck on small blocks: agreement (nu to 0.002, E to 0.5%, u to 1%) in plane stress
// and strain, and at ks/kn = -0.2.
TEST_F(Cli3dExplicit, CrosscheckAgreesInBothPlanesAndAtNegativeKs) {
  struct Point {
    double r;
    std::string plane;
  };
  for (const Point& p : {Point{0.2, "stress"}, Point{0.2, "strain"}, Point{-0.2, "stress"}}) {
    const fs::path c = write_case("x", block_case(4, 6, 4, p.r));
    const nlohmann::json j = run("crosscheck", c, base_ / ("x_" + p.plane + std::to_string(p.r)),
                                 "--set test.plane=" + p.plane);
    ASSERT_FALSE(j.is_null()) << output_;
    const auto& x = j["crosscheck"];
    EXPECT_TRUE(x["agrees"].get<bool>()) << x.dump(1);
    EXPECT_LT(x["u_rel_l2"].get<double>(), 0.01);
    EXPECT_LT(std::abs(x["nu_static"].get<double>() - x["nu_explicit"].get<double>()), 0.002);
    EXPECT_LT(std::abs(x["nu_fit_static"].get<double>() - x["nu_fit_explicit"].get<double>()),
              0.002);
    EXPECT_HAS(output_, "AGREE");
  }
}

// Below the block's ks/kn limit (-0.530 for 4 x 6 x 4 between the platens, test_instability)
// the explicit run stops, saying why and where to look; a stable one at -0.2 runs (above).
TEST_F(Cli3dExplicit, AnUnstableBlockStopsWithTheCauseNamed) {
  const fs::path c = write_case("unstable", block_case(4, 6, 4, -0.6));
  const bdem_test::CliRun r =
      bdem_test::run_bdem("explicit " + c.string() + " --quiet --out " + (base_ / "u").string());
  EXPECT_EQ(r.status, 3) << r.output;
  EXPECT_HAS(r.output, "the explicit run is unstable");
  EXPECT_HAS(r.output, "bonds.ks_ratio = -0.6");
  EXPECT_HAS(r.output, "bdem static");
  EXPECT_FALSE(fs::exists(base_ / "u" / "summary.json"));
  const bdem_test::CliRun x =
      bdem_test::run_bdem("crosscheck " + c.string() + " --quiet --out " + (base_ / "x").string());
  EXPECT_NE(x.status, 0) << x.output;
}

// The explicit DLSM takes the energy reading only: the pair reading is refused by key (exit 2),
// by the cross-check too, before its static solve.
TEST_F(Cli3dExplicit, ThePairReadingIsRefusedByKey) {
  const fs::path c = write_case("pair", block_case(4, 6, 4, 0.2));
  for (const char* command : {"explicit", "crosscheck"}) {
    const bdem_test::CliRun r =
        bdem_test::run_bdem(std::string(command) + " " + c.string() +
                            " --quiet --set bonds.dlsm_shear=pair --out " + (base_ / "p").string());
    EXPECT_EQ(r.status, 2) << command << "\n" << r.output;
    EXPECT_HAS(r.output, "bonds.dlsm_shear = \"pair\": the explicit DLSM takes the energy");
  }
}

} // namespace
