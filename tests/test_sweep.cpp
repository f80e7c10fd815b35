// Sweeps: the product of the varied values, each point the same as a static run of its own, with
// the packing, the bonds and the symbolic analysis shared where they do not change.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "drivers/run_case.hpp"
#include "drivers/run_sweep.hpp"

using namespace bdem;
namespace fs = std::filesystem;

namespace {
const std::string t10 = "[packing]\ntype = \"triangle\"\nN = 10\ndiameter = 20.0\n"
                        "[bonds]\nkn = 1e9\nks_ratio = 0.2\ndwr = 0.5\n";

fs::path write_case(const std::string& name, const std::string& text) {
  const fs::path d = fs::temp_directory_path() / ("bdem_sweep_" + std::to_string(::getpid()));
  fs::create_directories(d);
  std::ofstream(d / name) << text;
  return d / name;
}

std::vector<std::string> lines(const fs::path& f) {
  std::ifstream in(f);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);)
    v.push_back(l);
  return v;
}
} // namespace

TEST(Sweep, VaryListsAndRanges) {
  EXPECT_EQ(parse_vary("bonds.ks_ratio=0,0.2, 1").values,
            (std::vector<std::string>{"0", "0.2", "1"}));
  EXPECT_EQ(parse_vary("bonds.ks_ratio=0:1:0.25").values,
            (std::vector<std::string>{"0", "0.25", "0.5", "0.75", "1"}));
  // A step that does not add up exactly in binary still reaches STOP.
  EXPECT_EQ(parse_vary("bonds.dwr=0:0.3:0.1").values,
            (std::vector<std::string>{"0", "0.1", "0.2", "0.3"}));
  EXPECT_EQ(parse_vary("packing.N=20:10:-5").values, (std::vector<std::string>{"20", "15", "10"}));
  EXPECT_EQ(parse_vary("bonds.shear_lever=mid_gap,radius").key, "bonds.shear_lever");
  for (const char* bad : {"bonds.kn", "=1,2", "bonds.kn=", "bonds.kn=1,,2", "bonds.kn=0:1:0",
                          "bonds.kn=1:0:0.5", "bonds.kn=0:1", "bonds.kn=a:1:0.1"})
    EXPECT_THROW(parse_vary(bad), CaseError) << bad;
  try {
    parse_vary("bonds.kn=0:1:0");
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("--vary bonds.kn=0:1:0: STEP is zero"), std::string::npos)
        << e.what();
  }
}

TEST(Sweep, PointsAreTheProductFirstAxisSlowest) {
  const auto p = sweep_points({{"a", {"1", "2"}}, {"b", {"x", "y", "z"}}});
  ASSERT_EQ(p.size(), 6u);
  EXPECT_EQ(p[0], (std::vector<std::string>{"a=1", "b=x"}));
  EXPECT_EQ(p[2], (std::vector<std::string>{"a=1", "b=z"}));
  EXPECT_EQ(p[3], (std::vector<std::string>{"a=2", "b=x"}));
}

TEST(Sweep, PointsEqualTheirOwnStaticRunsAndShareOneAnalysis) {
  const fs::path f = write_case("t10.toml", t10);
  SweepOptions o;
  o.case_file = f.string();
  o.axes = {parse_vary("bonds.kn=1e9,2e9"), parse_vary("bonds.ks_ratio=0.2,0.5,1")};
  const SweepResult r = run_sweep(o);
  ASSERT_EQ(r.points.size(), 6u);
  EXPECT_EQ(r.failed, 0u);
  // Only values change: one packing, one bond network, one symbolic analysis for all six.
  EXPECT_EQ(r.packings_built, 1);
  EXPECT_EQ(r.networks_formed, 1);
  EXPECT_EQ(r.analyses, 1);
  for (std::size_t i = 0; i < 6; ++i) {
    const auto& s = r.points[i]["summary"];
    const StaticRun own = run_static_case(load_case(f.string(), sweep_points(o.axes)[i]), "");
    EXPECT_NEAR(s["nu"].get<double>(), own.measures.nu, 1e-12);
    EXPECT_NEAR(s["E"].get<double>() / own.measures.E, 1.0, 1e-12);
    EXPECT_EQ(s["analysis_reused"].get<bool>(), i > 0);
  }
  // Linear elasticity: E is proportional to kn, nu does not depend on it.
  for (std::size_t i = 0; i < 3; ++i) {
    const auto &a = r.points[i]["summary"], &b = r.points[i + 3]["summary"];
    EXPECT_NEAR(b["E"].get<double>() / a["E"].get<double>(), 2.0, 1e-9);
    EXPECT_NEAR(b["nu"].get<double>(), a["nu"].get<double>(), 1e-9);
  }
}

TEST(Sweep, ContactNumberSweepReformsBondsButKeepsThePacking) {
  const fs::path f =
      write_case("r.toml", "[packing]\ntype = \"random\"\nwidth = 300.0\nheight = 300.0\n"
                           "[bonds]\nks_ratio = 0.2\n");
  SweepOptions o;
  o.case_file = f.string();
  o.axes = {parse_vary("bonds.target_cn=5,6")};
  const SweepResult r = run_sweep(o);
  EXPECT_EQ(r.failed, 0u);
  EXPECT_EQ(r.packings_built, 1);
  EXPECT_EQ(r.networks_formed, 2);
  EXPECT_EQ(r.analyses, 2);
  EXPECT_NEAR(r.points[1]["summary"]["CN"].get<double>(), 6.0, 0.01);
}

TEST(Sweep, UnsolvablePointsAreRecordedAndTheSweepGoesOn) {
  const fs::path f =
      write_case("low.toml", "[packing]\ntype = \"random\"\nwidth = 300.0\nheight = 300.0\n"
                             "[bonds]\nks_ratio = 0.0\n");
  const fs::path out = f.parent_path() / "low_sweep";
  fs::remove_all(out);
  SweepOptions o;
  o.case_file = f.string();
  o.out_dir = out.string();
  o.axes = {parse_vary("bonds.target_cn=3.5,6")}; // central forces below CN 4: floppy
  const SweepResult r = run_sweep(o);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.failed, 1u);
  EXPECT_EQ(r.points[0]["status"], "error");
  EXPECT_FALSE(r.points[0]["error"].get<std::string>().empty());
  EXPECT_EQ(r.points[1]["status"], "ok");
  // A sweep with failed points is no complete result: it goes beside the folder's earlier one.
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  const auto csv = lines(out / "partial" / "sweep.csv");
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv[0].rfind("point,status,bonds.target_cn,", 0), 0u) << csv[0];
  EXPECT_NE(csv[0].find(",nu_fit,"), std::string::npos);
  EXPECT_NE(csv[0].find(",walls.top.normal_force,"), std::string::npos);
  EXPECT_EQ(csv[1].rfind("0,error,3.5,", 0), 0u) << csv[1];
  EXPECT_EQ(csv[2].rfind("1,ok,6,", 0), 0u) << csv[2];
  std::ifstream in(out / "partial" / "sweep.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("complete"), false);
  EXPECT_EQ(j.at("incomplete"), "1 of 2 points could not be solved");
}

TEST(Sweep, BadPointsStopTheSweepBeforeAnySolve) {
  const fs::path f = write_case("t10b.toml", t10);
  const fs::path out = f.parent_path() / "bad_sweep";
  fs::remove_all(out);
  SweepOptions o;
  o.case_file = f.string();
  o.out_dir = out.string();
  o.axes = {parse_vary("bonds.ks_ratio=0.2,-1")};
  try {
    run_sweep(o);
    FAIL() << "a negative ks_ratio was accepted";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("bonds.ks_ratio"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  o.axes = {parse_vary("bonds.kn=1e9"), parse_vary("bonds.kn=2e9")};
  EXPECT_THROW(run_sweep(o), CaseError);
}

TEST(Sweep, FloppyParticlesAreAnErrorOrRemoved) {
  // Central forces only (ks = 0) at the isostatic CN 4: the rattler rule (fewer than 2 bonds)
  // leaves floppy clusters, which the mechanism diagnosis finds.
  const std::string text = "[packing]\ntype = \"random\"\nwidth = 400.0\nheight = 400.0\n"
                           "[bonds]\ntarget_cn = 4.0\nks_ratio = 0.0\n";
  EXPECT_THROW(run_static_case(parse_case(text, "f.toml"), ""), ModelError);
  const StaticRun run = run_static_case(parse_case(text, "f.toml", {"bonds.floppy=remove"}), "");
  EXPECT_GT(run.summary["floppy_removed"].get<std::size_t>(), 0u);
  EXPECT_LT(run.result.residual, 1e-9);
  EXPECT_LT(run.result.force_residual, 1e-9);
  // Or kept, with the mechanisms given zero amplitude: every bond stays, equilibrium holds to
  // round-off, and the loaded skeleton answers as it does without the floppy disks.
  const StaticRun zero = run_static_case(parse_case(text, "f.toml", {"bonds.floppy=zero"}), "");
  EXPECT_GT(zero.summary["mechanism_particles"].get<std::size_t>(), 0u);
  EXPECT_EQ(zero.summary["floppy_removed"].get<std::size_t>(), 0u);
  EXPECT_EQ(zero.model.particles.size(),
            run.model.particles.size() + run.summary["floppy_removed"].get<std::size_t>());
  EXPECT_LT(zero.result.residual, 1e-9);
  EXPECT_LT(zero.result.force_residual, 1e-9);
  EXPECT_NEAR(zero.measures.E_fit / run.measures.E_fit, 1.0, 0.05);
  // A network without floppy particles is left as it is.
  const StaticRun stiff = run_static_case(
      parse_case(text, "f.toml", {"bonds.floppy=remove", "bonds.ks_ratio=0.2"}), "");
  EXPECT_EQ(stiff.summary["floppy_removed"].get<std::size_t>(), 0u);
}
