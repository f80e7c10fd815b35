// Checkpoints of explicit runs: a run stopped and resumed from its checkpoint is the run that was
// never stopped, bit for bit (bonds breaking, contacts forming, energy books and history alike),
// and a failed write keeps the previous checkpoint.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "drivers/run_cutting.hpp"
#include "drivers/run_explicit.hpp"
#include "drivers/run_strength.hpp"
#include "io/CaseFile.hpp"
#include "io/Checkpoint.hpp"
#include "tests/builders.hpp"

using namespace bdem;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* kCase = "[packing]\nN = 10\n[bonds]\nks_ratio = 0.2\ntensile_strength = 2e5\n"
                    "cohesion = 4e5\nfriction_angle = 30\n[test]\ndisplacement = 0.5\n"
                    "velocity = 1.0\n[explicit]\nmax_steps = 1500\n";

class CheckpointTest : public ::testing::Test {
protected:
  fs::path base_ = fs::temp_directory_path() / ("bdem_checkpoint_" + std::to_string(::getpid()));
  void SetUp() override { fs::remove_all(base_); }
  void TearDown() override { fs::remove_all(base_); }
};
} // namespace

TEST_F(CheckpointTest, ResumedRunIsTheUninterruptedRunBitForBit) {
  const CaseConfig c = parse_case(kCase, "breaking.toml");
  ExplicitRunOptions whole;
  whole.out_dir = (base_ / "whole").string();
  const ExplicitRun a = run_explicit_case(c, whole);
  ASSERT_GT(a.summary.at("broken_bonds").get<std::size_t>(), 0u);

  ExplicitRunOptions first;
  first.out_dir = (base_ / "split").string();
  first.checkpoint_every = 500;
  first.stop_after = 1200; // killed at 1200: the checkpoint of step 1000 is what is left
  run_explicit_case(c, first);
  ASSERT_TRUE(fs::exists(base_ / "split" / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(base_ / "split" / "summary.json"));

  const Checkpoint cp = read_checkpoint(base_ / "split" / "checkpoint.h5");
  EXPECT_EQ(cp.state.count("run/steps"), 1000);
  ExplicitRunOptions rest;
  rest.out_dir = first.out_dir;
  rest.resume = &cp;
  const ExplicitRun b = run_explicit_case(parse_case(cp.case_toml, "checkpoint.h5"), rest);
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(b.u, a.u) << "the resumed run drifted from the uninterrupted one";
  EXPECT_EQ(b.summary.at("broken_bonds"), a.summary.at("broken_bonds"));
  EXPECT_EQ(b.summary.at("energy"), a.summary.at("energy"));
  EXPECT_EQ(b.summary.at("contacts"), a.summary.at("contacts"));
  EXPECT_EQ(slurp(base_ / "split" / "history.csv"), slurp(base_ / "whole" / "history.csv"));
}

// A law of other particles (bonds.law = "central": points, two DOFs each) checkpoints its own
// state: resumed, its run is the uninterrupted one too.
TEST_F(CheckpointTest, CentralLawRunResumesBitForBit) {
  const CaseConfig c = parse_case("[packing]\nN = 10\n[bonds]\nlaw = \"central\"\n[test]\n"
                                  "displacement = 0.5\nvelocity = 0.02\n",
                                  "central.toml");
  ExplicitRunOptions whole;
  whole.out_dir = (base_ / "whole").string();
  const ExplicitRun a = run_explicit_case(c, whole);
  ASSERT_GT(a.steps, 1200);
  ExplicitRunOptions first;
  first.out_dir = (base_ / "split").string();
  first.checkpoint_every = 500;
  first.stop_after = 1200;
  run_explicit_case(c, first);
  const Checkpoint cp = read_checkpoint(base_ / "split" / "checkpoint.h5");
  EXPECT_EQ(cp.state.count("run/steps"), 1000);
  EXPECT_EQ(cp.state.real.count("disks/theta"), 0u) << "points have no rotation";
  ExplicitRunOptions rest;
  rest.out_dir = first.out_dir;
  rest.resume = &cp;
  const ExplicitRun b = run_explicit_case(parse_case(cp.case_toml, "checkpoint.h5"), rest);
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(b.u, a.u) << "the resumed run drifted from the uninterrupted one";
  EXPECT_EQ(b.summary.at("energy"), a.summary.at("energy"));
  EXPECT_EQ(slurp(base_ / "split" / "history.csv"), slurp(base_ / "whole" / "history.csv"));
}

// The cutting and strength drivers keep state of their own (the peak and mean cutting force; the
// peak, the curve to it, the first break): it travels in the checkpoint too.
template <class Run, class Runner>
void expect_resume_is_whole(const fs::path& base, const CaseConfig& c, Runner run, long every,
                            long stop, const std::vector<std::string>& keys) {
  ExplicitRunOptions whole;
  whole.out_dir = (base / "whole").string();
  const Run a = run(c, whole);
  ASSERT_GT(a.steps, stop) << "the run ends before it is stopped";
  ExplicitRunOptions first;
  first.out_dir = (base / "split").string();
  first.checkpoint_every = every;
  first.stop_after = stop;
  run(c, first);
  const Checkpoint cp = read_checkpoint(base / "split" / "checkpoint.h5");
  ExplicitRunOptions rest;
  rest.out_dir = first.out_dir;
  rest.resume = &cp;
  const Run b = run(parse_case(cp.case_toml, "checkpoint.h5"), rest);
  EXPECT_EQ(b.steps, a.steps);
  EXPECT_EQ(b.u, a.u) << "the resumed run drifted from the uninterrupted one";
  for (const auto& k : keys)
    EXPECT_EQ(b.summary.at(k), a.summary.at(k)) << k;
  EXPECT_EQ(slurp(base / "split" / "history.csv"), slurp(base / "whole" / "history.csv"));
}

TEST_F(CheckpointTest, ResumedCuttingRunIsTheUninterruptedRun) {
  const CaseConfig c =
      parse_case(test::rock_case(60, 30) +
                     "ks_ratio = 0.2\ndwr = 0.5\ntensile_strength = 2e6\ncohesion = "
                     "4e6\nfriction_angle = 30.0\n"
                     "[test]\ntype = \"cutting\"\ncut_depth = 6.0\ncut_length = 10.0\n[explicit]\n"
                     "damping = 0.1\nsafety = 0.25\n",
                 "cut.toml");
  expect_resume_is_whole<CuttingRun>(base_, c, run_cutting_case, 3000, 7000,
                                     {"cutting", "broken_bonds", "energy", "fragments"});
}

TEST_F(CheckpointTest, ResumedStrengthRunIsTheUninterruptedRun) {
  const CaseConfig c = parse_case(
      test::rock_case(40, 80) +
          "ks_ratio = 0.2\ndwr = 0.5\ntensile_strength = 2e6\ncohesion = 4e6\nfriction_angle = "
          "30.0\n"
          "[test]\ntype = \"ucs_failure\"\nvelocity = 0.005\n[explicit]\ndamping = 0.7\n",
      "ucs.toml");
  // Stopped after the first break and before the peak: the curve, the peak so far and the first
  // break come back from the checkpoint.
  expect_resume_is_whole<StrengthRun>(base_, c, run_strength_case, 4000, 30000,
                                      {"strength", "broken_bonds", "energy", "stopped_by"});
}

TEST_F(CheckpointTest, FailedWriteKeepsThePreviousCheckpoint) {
  Checkpoint first;
  first.state.put("x", std::vector<double>{1, 2, 3});
  first.state.put_count("run/steps", 10);
  first.case_toml = "[packing]\nN = 10\n";
  write_checkpoint(base_, first);
  // The next write cannot create its temporary (a folder holds its name): it fails, and the
  // checkpoint of step 10 is still there, whole.
  fs::create_directories(base_ / (".checkpoint.h5.tmp-" + std::to_string(::getpid())) / "x");
  Checkpoint second = first;
  second.state.put_count("run/steps", 20);
  EXPECT_ANY_THROW(write_checkpoint(base_, second));
  const Checkpoint back = read_checkpoint(base_ / "checkpoint.h5");
  EXPECT_EQ(back.state.count("run/steps"), 10);
  EXPECT_EQ(back.state.reals("x"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(back.case_toml, first.case_toml);
  EXPECT_THROW(read_checkpoint(base_ / "nothing.h5"), std::runtime_error);
}
