// The `bdem` command line as a user meets it: exit status, messages, outputs on disk.
#include <gtest/gtest.h>

#include <cstdlib>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

#include "tests/run_bdem.hpp"

namespace fs = std::filesystem;

namespace {
using bdem_test::CliRun;
CliRun bdem(const std::string& args) {
  return bdem_test::run_bdem(args);
}

fs::path scratch(const std::string& name) {
  return bdem_test::scratch_dir("cli", name);
}

fs::path write_case(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path f = dir / name;
  std::ofstream(f) << text;
  return f;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string good = "[packing]\ntype = \"triangle\"\nN = 8\ndiameter = 20.0\n"
                         "[bonds]\ngap = 0.2\nkn = 1e9\nks_ratio = 0.2\ndwr = 0.5\n"
                         "[test]\ntype = \"ucs\"\ndisplacement = 0.01\n";
#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)
#define ASSERT_HAS(msg, part) ASSERT_NE((msg).find(part), std::string::npos) << (msg)
} // namespace

TEST(Cli, ShippedCaseSolvesAndWritesItsOutputs) {
  const fs::path out = scratch("shipped");
  const CliRun r =
      bdem("static " + std::string(BDEM_SOURCE_DIR) + "/cases/ucs_t20.toml --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "nu (Eq. 29)");
  const std::string s = slurp(out / "summary.json");
  for (const char* key : {"\"case\"", "\"particles\"", "\"bonds\"", "\"dofs\"", "\"CN\"", "\"nu\"",
                          "\"E\"", "\"E_internal\"", "\"nu_plane_strain\"", "\"E_plane_strain\"",
                          "\"solver\"", "\"residual\"", "\"assemble\"", "\"factor\"", "\"solve\""})
    EXPECT_HAS(s, key);
  EXPECT_HAS(s, "\"case\": \"ucs_t20\"");
  EXPECT_TRUE(fs::exists(out / "result.h5"));
  EXPECT_TRUE(fs::exists(out / "result.xdmf"));
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(Cli, SetOverridesAnyKey) {
  const fs::path d = scratch("set");
  const fs::path c = write_case(d, "c.toml", good);
  const CliRun a = bdem("static " + c.string() + " --out " + (d / "a").string());
  const CliRun b =
      bdem("static " + c.string() + " --set bonds.ks_ratio=1.0 --out " + (d / "b").string());
  ASSERT_EQ(a.status, 0) << a.output;
  ASSERT_EQ(b.status, 0) << b.output;
  EXPECT_HAS(slurp(d / "b" / "summary.json"), "\"ks_ratio\": 1.0");
  EXPECT_NE(slurp(d / "a" / "summary.json"), slurp(d / "b" / "summary.json"));
}

TEST(Cli, BadInputsStopWithTheKeyAndTheFile) {
  const fs::path d = scratch("bad");
  struct Bad {
    std::string name, from, to, expect;
  } cases[] = {
      {"unknown.toml", "kn = 1e9", "kn = 1e9\nstiffness = 3", "unknown key 'bonds.stiffness'"},
      {"type.toml", "N = 8", "N = \"eight\"", "packing.N: expected an integer"},
      {"negative.toml", "kn = 1e9", "kn = -1e9", "bonds.kn: must be >= 1e-6"},
      {"dwr.toml", "dwr = 0.5", "dwr = 1.2", "bonds.dwr: must be <= 1 (range [0, 1])"},
      {"small.toml", "N = 8", "N = 1", "packing.N: must be >= 2"},
      {"nan.toml", "ks_ratio = 0.2", "ks_ratio = nan", "bonds.ks_ratio: must be a finite number"},
      {"malformed.toml", "[test]", "[test", "malformed TOML"},
  };
  for (const auto& b : cases) {
    std::string text = good;
    text.replace(text.find(b.from), b.from.size(), b.to);
    const fs::path f = write_case(d, b.name, text);
    const CliRun r = bdem("static " + f.string() + " --out " + (d / "out").string());
    EXPECT_EQ(r.status, 2) << b.name << ": " << r.output;
    EXPECT_HAS(r.output, b.expect);
    EXPECT_HAS(r.output, b.name);
  }
  const CliRun missing = bdem("static " + (d / "nope.toml").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_HAS(missing.output, "nope.toml: cannot open");
  const CliRun set =
      bdem("static " + write_case(d, "ok.toml", good).string() + " --set bonds.kn=-3");
  EXPECT_EQ(set.status, 2);
  EXPECT_HAS(set.output, "--set: bonds.kn: must be >= 1e-6");
}

TEST(Cli, FailedRunKeepsEarlierResults) {
  const fs::path d = scratch("keep");
  const fs::path c = write_case(d, "c.toml", good);
  ASSERT_EQ(bdem("static " + c.string() + " --out " + (d / "o").string()).status, 0);
  const std::string before = slurp(d / "o" / "summary.json");
  const std::string h5_before = slurp(d / "o" / "result.h5");
  const CliRun bad =
      bdem("static " + c.string() + " --set bonds.kn=nan --out " + (d / "o").string());
  EXPECT_NE(bad.status, 0);
  EXPECT_EQ(slurp(d / "o" / "summary.json"), before);
  EXPECT_EQ(slurp(d / "o" / "result.h5"), h5_before);
}

TEST(Cli, HelpDocumentsCommandsAndKeys) {
  const CliRun top = bdem("--help");
  EXPECT_EQ(top.status, 0);
  EXPECT_HAS(top.output, "static");
  const CliRun st = bdem("static --help");
  EXPECT_EQ(st.status, 0);
  for (const char* k :
       {"--set", "--out", "packing.N", "bonds.ks_ratio", "bonds.shear_lever", "walls.kn",
        "test.displacement", "solver.type", "explicit.damping", "explicit.dt", "test.velocity"})
    EXPECT_HAS(st.output, k);
  for (const char* sub : {"explicit", "crosscheck"}) {
    const CliRun h = bdem(std::string(sub) + " --help");
    EXPECT_EQ(h.status, 0);
    EXPECT_HAS(h.output, "--quiet");
    EXPECT_HAS(h.output, "Exit status");
  }
  EXPECT_NE(bdem("").status, 0);
  EXPECT_NE(bdem("frobnicate").status, 0);
}

TEST(Cli, ExplicitRunWritesHistoryAndFrames) {
  const fs::path d = scratch("explicit");
  const fs::path c = write_case(d, "c.toml", good);
  const CliRun r =
      bdem("explicit " + c.string() + " --every 100 --quiet --out " + (d / "o").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "static tolerance reached");
  const std::string s = slurp(d / "o" / "summary.json");
  EXPECT_HAS(s, "\"converged\": true");
  EXPECT_HAS(s, "\"stopped_by\": \"tolerance\"");
  const std::string h = slurp(d / "o" / "history.csv");
  EXPECT_EQ(h.rfind("step,time,wall_force,wall_displacement,nu,E,unbalanced_ratio,broken_bonds,"
                    "kinetic_energy",
                    0),
            0u);
  EXPECT_HAS(slurp(d / "o" / "result.xdmf"), "Temporal");
  EXPECT_TRUE(fs::exists(d / "o" / "result.h5"));
}

TEST(Cli, TimeStepAboveTheLimitIsRefusedWithTheLimit) {
  const fs::path d = scratch("dt");
  const fs::path c = write_case(d, "c.toml", good);
  const CliRun r =
      bdem("explicit " + c.string() + " --set explicit.dt=10 --quiet --out " + (d / "o").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_HAS(r.output, "above the stability limit");
  EXPECT_FALSE(fs::exists(d / "o" / "summary.json"));
}

// A run stopped by explicit.max_steps is no answer: exit 4, and its output goes to DIR/partial,
// beside the earlier complete results, which stay as they were.
TEST(Cli, StepCapIsSaidClearlyAndKeepsTheEarlierResults) {
  const fs::path d = scratch("cap");
  const fs::path c = write_case(d, "c.toml", good);
  const CliRun done = bdem("explicit " + c.string() + " --quiet --out " + (d / "o").string());
  ASSERT_EQ(done.status, 0) << done.output;
  std::map<std::string, std::string> before;
  for (const char* f : {"summary.json", "history.csv", "result.h5", "result.xdmf"})
    before[f] = slurp(d / "o" / f);
  const CliRun r = bdem("explicit " + c.string() + " --set explicit.max_steps=20 --quiet --out " +
                        (d / "o").string());
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_HAS(r.output, "STOPPED BY explicit.max_steps");
  EXPECT_HAS(r.output, (d / "o" / "partial").string());
  for (const auto& [f, text] : before)
    EXPECT_EQ(slurp(d / "o" / f), text) << f;
  const auto j = nlohmann::json::parse(slurp(d / "o" / "partial" / "summary.json"));
  EXPECT_EQ(j.at("stopped_by"), "max_steps");
  EXPECT_EQ(j.at("complete"), false);
  EXPECT_HAS(j.at("incomplete").get<std::string>(), "explicit.max_steps = 20");
  EXPECT_EQ(j.at("steps"), 20);
  for (const char* f : {"history.csv", "result.h5", "result.xdmf"})
    EXPECT_TRUE(fs::exists(d / "o" / "partial" / f)) << f;
  // The next complete run replaces the results and clears partial/.
  const CliRun again = bdem("explicit " + c.string() + " --quiet --out " + (d / "o").string());
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_FALSE(fs::exists(d / "o" / "partial"));
}

TEST(Cli, CrosscheckAgreesOnTheShippedCase) {
  const fs::path out = scratch("crosscheck");
  const CliRun r = bdem("crosscheck " + std::string(BDEM_SOURCE_DIR) +
                        "/cases/ucs_t20.toml --quiet --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "AGREE");
  const std::string s = slurp(out / "summary.json");
  for (const char* key :
       {"\"crosscheck\"", "\"nu_static\"", "\"nu_explicit\"", "\"E_static\"", "\"E_explicit\"",
        "\"u_rel_l2\"", "\"steps\"", "\"seconds_static\"", "\"seconds_explicit\"", "\"speedup\""})
    EXPECT_HAS(s, key);
}

TEST(Cli, AnalyzeReportsTheAffineTensorBesideTheClosedForm) {
  const fs::path d = scratch("analyze");
  const fs::path c = write_case(d, "c.toml", good);
  const CliRun r = bdem("analyze " + c.string() + " --out " + (d / "o").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "(1 - r)/(3 + r)");
  const std::string s = slurp(d / "o" / "analysis.json");
  for (const char* key : {"\"C\"", "\"isotropic\"", "\"anisotropy\"", "\"closed_form\"",
                          "\"nu_3d_eq23\"", "\"alpha\""})
    EXPECT_HAS(s, key);
}

TEST(Cli, ShippedRandomCaseSolves) {
  const fs::path out = scratch("random");
  const CliRun r = bdem("static " + std::string(BDEM_SOURCE_DIR) + "/cases/ucs_random.toml --out " +
                        out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(slurp(out / "summary.json"), "\"target_cn\": 5.0");
}

TEST(Cli, SweepWritesOneRowPerPointAndSaysWhatItShared) {
  const fs::path dir = scratch("sweep");
  const fs::path f = write_case(dir, "s.toml", good);
  const CliRun r = bdem("sweep " + f.string() +
                        " --vary bonds.ks_ratio=0.2:0.6:0.2 --vary bonds.kn=1e9,2e9 --quiet "
                        "--no-plot --out " +
                        (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "6 points (0 failed)");
  EXPECT_HAS(r.output, "1 symbolic analyses");
  std::istringstream csv(slurp(dir / "out" / "sweep.csv"));
  std::string line;
  int rows = -1;
  while (std::getline(csv, line))
    ++rows;
  EXPECT_EQ(rows, 6);
  const CliRun bad = bdem("sweep " + f.string() + " --vary bonds.nope=1,2 --no-plot");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_HAS(bad.output, "unknown key 'bonds.nope'");
}

TEST(Cli, CalibrateWritesACaseThatReproducesTheTargets) {
  const fs::path dir = scratch("calibrate");
  const fs::path f = write_case(dir, "c.toml", good);
  const CliRun r =
      bdem("calibrate " + f.string() + " --E 2e9 --nu 0.1 --out " + (dir / "cal").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "reached: nu = 0.1");
  const fs::path written = dir / "cal" / "c_calibrated.toml";
  ASSERT_TRUE(fs::exists(written)) << r.output;
  const CliRun s = bdem("static " + written.string() + " --out " + (dir / "check").string());
  ASSERT_EQ(s.status, 0) << s.output;
  const std::string summary = slurp(dir / "check" / "summary.json");
  const auto field = [&](const std::string& k) {
    const auto at = summary.find("\"" + k + "\": ");
    return std::stod(summary.substr(at + k.size() + 4));
  };
  EXPECT_NEAR(field("nu"), 0.1, 1e-3);
  EXPECT_NEAR(field("E") / 2e9, 1.0, 1e-3);
  const CliRun far =
      bdem("calibrate " + f.string() + " --E 2e9 --nu 0.9 --out " + (dir / "far").string());
  EXPECT_EQ(far.status, 6) << far.output;
  EXPECT_HAS(far.output, "unreachable");
}

TEST(Cli, SweepDrawsItsPlotsWhenMatplotlibIsThere) {
  const fs::path dir = scratch("sweep_plot");
  const fs::path f = write_case(dir, "p.toml", good);
  const CliRun r = bdem("sweep " + f.string() +
                        " --vary bonds.ks_ratio=0.1,0.3 --vary bonds.dwr=0,0.5 --quiet --out " +
                        (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("plotting failed"), std::string::npos) << r.output;
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-matplotlib is not installed (scripts/setup installs it)";
  for (const char* png : {"nu_fit_vs_ks_ratio.png", "nu_vs_ks_ratio.png", "E_vs_ks_ratio.png"})
    EXPECT_GT(fs::file_size(dir / "out" / png), 1000u) << png << "\n" << r.output;
}

TEST(Cli, CompareWritesTheLinesAndSummary) {
  const fs::path dir = scratch("compare");
  const fs::path f = write_case(
      dir, "p.toml",
      "[packing]\ntype = \"triangle\"\nN = 30\n[bonds]\ngap = 0.2\nks_ratio = 0.2\n[test]\n"
      "type = \"punch\"\npunch_width = 120.0\ndisplacement = 0.05\n");
  const CliRun r = bdem("compare " + f.string() + " --no-plot --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "constants from the UCS");
  EXPECT_HAS(r.output, "punch force: DEM");
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "out" / "result.h5"));
  EXPECT_HAS(slurp(dir / "out" / "summary.json"), "\"rel_l2_uy\"");
  int csvs = 0;
  for (const auto& e : fs::directory_iterator(dir / "out" / "lines"))
    csvs += e.path().extension() == ".csv";
  EXPECT_EQ(csvs, 2);
  const CliRun s = bdem("static " + f.string() + " --out " + (dir / "static").string());
  ASSERT_EQ(s.status, 0) << s.output;
  EXPECT_HAS(s.output, "punch test");
  const CliRun e = bdem("explicit " + f.string() + " --quiet --out " + (dir / "ex").string());
  EXPECT_EQ(e.status, 2) << e.output;
  EXPECT_HAS(e.output, "the punch test runs with bdem static and bdem compare");
}

// `bdem explicit --checkpoint-every` and `bdem resume DIR`: resuming from the last checkpoint
// (step 2800 of 3000) ends exactly where the run ended, in summary.json and history.csv.
TEST(Cli, ResumeFromTheLastCheckpointEndsWhereTheRunEnded) {
  const fs::path d = scratch("resume");
  const fs::path c = write_case(d, "c.toml", good);
  const std::string sets = " --set packing.N=10 --set bonds.tensile_strength=2e5 "
                           "--set test.displacement=0.5 --set test.velocity=1 "
                           "--set explicit.max_steps=3000 --quiet";
  const CliRun run =
      bdem("explicit " + c.string() + sets + " --checkpoint-every 700 --out " + (d / "o").string());
  ASSERT_EQ(run.status, 4) << run.output; // stopped by max_steps, as asked: into partial/
  ASSERT_TRUE(fs::exists(d / "o" / "checkpoint.h5"));
  const std::string summary = slurp(d / "o" / "partial" / "summary.json");
  const std::string history = slurp(d / "o" / "partial" / "history.csv");
  ASSERT_HAS(summary, "\"stopped_by\": \"max_steps\"");
  const CliRun again = bdem("resume " + (d / "o").string() + " --quiet");
  EXPECT_EQ(again.status, 4) << again.output;
  EXPECT_HAS(again.output, "resumed at step 2800");
  EXPECT_EQ(slurp(d / "o" / "partial" / "history.csv"), history);
  // The summary is the same but for the run's wall-clock seconds.
  const auto strip = [](std::string s) {
    const auto at = s.find("\"seconds\"");
    return at == std::string::npos ? s : s.substr(0, at);
  };
  EXPECT_EQ(strip(slurp(d / "o" / "partial" / "summary.json")), strip(summary));
  const CliRun none = bdem("resume " + (d / "nothing").string());
  EXPECT_NE(none.status, 0);
  EXPECT_HAS(none.output, "no such checkpoint");
}

// The shipped cutting case runs through `bdem explicit` (here on a small block) and reports the
// cutting force, broken bonds and fragments.
TEST(Cli, ShippedCuttingCaseRuns) {
  const fs::path d = scratch("cutting");
  const CliRun r = bdem("explicit " + std::string(BDEM_SOURCE_DIR) +
                        "/cases/cutting_ks02.toml --set packing.width=120 --set packing.height=60 "
                        "--set test.cut_depth=10 --set test.cut_length=20 --quiet --out " +
                        (d / "o").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "cutting force x: peak");
  EXPECT_HAS(r.output, "fragments");
  const std::string summary = slurp(d / "o" / "summary.json");
  EXPECT_HAS(summary, "\"fracture_length\"");
  EXPECT_HAS(slurp(d / "o" / "history.csv"), "cutting_force_x");
  // Frames carry the broken flags (scripts/plot_fragments draws them).
  EXPECT_HAS(slurp(d / "o" / "result.h5"), "bond_broken");
}

TEST(Cli, StrengthRunsBothTestsAndGivesTheirRatio) {
  const fs::path d = scratch("strength");
  const CliRun r = bdem("strength " + std::string(BDEM_SOURCE_DIR) +
                        "/cases/ucs_failure.toml --set packing.width=60 --set packing.height=120 "
                        "--set test.velocity=0.0075 --quiet --out " +
                        (d / "o").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_HAS(r.output, "peak strength (UCS)");
  EXPECT_HAS(r.output, "tensile strength");
  const auto j = nlohmann::json::parse(slurp(d / "o" / "summary.json"));
  const double c = j.at("compressive_strength"), t = j.at("tensile_strength");
  EXPECT_GT(t, 0);
  EXPECT_DOUBLE_EQ(j.at("ratio").get<double>(), c / t);
  EXPECT_EQ(j.at("ucs_failure").at("strength").at("peak_stress").get<double>(), c);
  EXPECT_EQ(j.at("brazilian").at("test"), "brazilian");
  for (const char* test : {"ucs_failure", "brazilian"}) {
    EXPECT_HAS(slurp(d / "o" / test / "history.csv"), "stress,top_force,bottom_force,broken_bonds");
    EXPECT_TRUE(fs::exists(d / "o" / test / "result.h5")) << test;
  }
  // A static solve of a failure test is refused with the reason.
  const CliRun s = bdem("static " + std::string(BDEM_SOURCE_DIR) + "/cases/ucs_failure.toml");
  EXPECT_EQ(s.status, 2) << s.output;
  EXPECT_HAS(s.output, "ucs_failure");
  EXPECT_EQ(r.output.find("plotting failed"), std::string::npos) << r.output;
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-matplotlib is not installed (scripts/setup installs it)";
  EXPECT_GT(fs::file_size(d / "o" / "strength.png"), 1000u) << r.output;
}

// Cutting and strength tests stopped by explicit.max_steps are no answer either: exit 4, said,
// and `bdem strength` gives no ratio of strengths its specimens never reached.
TEST(Cli, CuttingStoppedByTheStepCapExitsFour) {
  const fs::path d = scratch("cutting_cap");
  const CliRun r = bdem("explicit " + std::string(BDEM_SOURCE_DIR) +
                        "/cases/cutting_ks02.toml --set packing.width=120 --set packing.height=60 "
                        "--set test.cut_depth=10 --set test.cut_length=20 "
                        "--set explicit.max_steps=50 --quiet --out " +
                        (d / "o").string());
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_HAS(r.output, "STOPPED BY explicit.max_steps");
  EXPECT_HAS(r.output, "before the cutter travelled test.cut_length");
  EXPECT_FALSE(fs::exists(d / "o" / "summary.json"));
  EXPECT_HAS(slurp(d / "o" / "partial" / "summary.json"), "\"complete\": false");
  EXPECT_TRUE(fs::exists(d / "o" / "partial" / "cut_surface.csv"));
}

TEST(Cli, StrengthStoppedByTheStepCapGivesNoRatio) {
  const fs::path d = scratch("strength_cap");
  const CliRun r = bdem("strength " + std::string(BDEM_SOURCE_DIR) +
                        "/cases/ucs_failure.toml --set packing.width=60 --set packing.height=120 "
                        "--set test.velocity=0.0075 --set explicit.max_steps=200 --no-plot "
                        "--quiet --out " +
                        (d / "o").string());
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_HAS(r.output, "no strength ratio");
  EXPECT_HAS(r.output, "the ucs_failure run stopped by explicit.max_steps = 200");
  EXPECT_EQ(r.output.find("compressive / tensile strength"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "o" / "summary.json"));
  const auto j = nlohmann::json::parse(slurp(d / "o" / "partial" / "summary.json"));
  EXPECT_EQ(j.at("complete"), false);
  EXPECT_FALSE(j.contains("ratio"));
  EXPECT_TRUE(fs::exists(d / "o" / "partial" / "ucs_failure" / "result.h5"));
  EXPECT_TRUE(fs::exists(d / "o" / "partial" / "brazilian" / "history.csv"));
}

TEST(Cli, StrengthOfSpecimensThatNeverBrokeGivesNoRatio) {
  const fs::path d = scratch("strength_unbroken");
  const CliRun r = bdem("strength " + std::string(BDEM_SOURCE_DIR) +
                        "/cases/ucs_failure.toml --set packing.width=60 --set packing.height=120 "
                        "--set test.velocity=0.0075 --set test.max_strain=0.0005 --no-plot "
                        "--quiet --out " +
                        (d / "o").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_HAS(r.output, "the ucs_failure run reached test.max_strain with no bond broken");
  EXPECT_EQ(r.output.find("compressive / tensile strength"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "o" / "summary.json"));
  EXPECT_FALSE(
      nlohmann::json::parse(slurp(d / "o" / "partial" / "summary.json")).contains("ratio"));
}

// With solver.type = "auto" (the default), --petsc asks for PETSc; with CHOLMOD named (the
// shipped case) it is refused as before.
TEST(Cli, PetscOptionsUnderAutoMeanPetsc) {
  // PETSc starts MPI, and OpenMPI's plugins leak past MPI_Finalize: the debug preset's leak
  // check would fail the run for them (the PETSc test executables run with it off too).
  const char* saved = std::getenv("ASAN_OPTIONS");
  const std::string before = saved ? saved : "";
  setenv("ASAN_OPTIONS", "detect_leaks=0:abort_on_error=0", 1);
  struct Restore {
    bool had;
    std::string value;
    ~Restore() { had ? setenv("ASAN_OPTIONS", value.c_str(), 1) : unsetenv("ASAN_OPTIONS"); }
  } restore{saved != nullptr, before};
  const fs::path d = bdem_test::scratch_dir("cli", "auto_petsc");
  const std::string t20 = std::string(BDEM_SOURCE_DIR) + "/cases/ucs_t20.toml";
  const CliRun chosen = bdem("static " + t20 + " --set solver.type=auto --petsc \"-ksp_rtol " +
                             "1e-10\" --out " + (d / "p").string());
  ASSERT_EQ(chosen.status, 0) << chosen.output;
  const auto j = nlohmann::json::parse(slurp(d / "p" / "summary.json"));
  EXPECT_EQ(j["solver"], "petsc");
  EXPECT_FALSE(j.contains("solver_choice")); // asked for, not chosen
  const CliRun named =
      bdem("static " + t20 + " --petsc \"-ksp_rtol 1e-10\" --out " + (d / "c").string());
  EXPECT_EQ(named.status, 2);
  EXPECT_HAS(named.output, "--petsc is for solver.type");
  fs::remove_all(d);
}
