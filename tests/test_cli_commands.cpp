// Every registered loading test runs with the commands it declares (`bdem --help` lists them,
// from the registry) and with no other: a command it does not declare exits 2 with the test's
// refusal, `FILE: test.type = "NAME": <where it runs>`. Each test is tried on a small case of
// its own, with a step cap that stops the explicit runs early (exit 4 is a run).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "tests/run_bdem.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kCases = std::string(BDEM_SOURCE_DIR) + "/cases/";

// A small case of each test: a case file (written when `text` is given) and its overrides, and
// those a command needs besides (the strength tests' static run is their quasi-static method).
struct Sample {
  std::string text, file, sets;
  std::map<std::string, std::string> command_sets = {};
};
const std::map<std::string, Sample>& samples() {
  static const std::map<std::string, Sample> s = {
      {"ucs",
       {"[packing]\ntype = \"triangle\"\nN = 8\n[bonds]\ngap = 0.2\nks_ratio = 0.2\ndwr = 0.5\n"
        "[test]\ntype = \"ucs\"\n",
        "", ""}},
      {"punch",
       {"[packing]\ntype = \"triangle\"\nN = 30\n[bonds]\ngap = 0.2\nks_ratio = 0.2\n[test]\n"
        "type = \"punch\"\npunch_width = 120.0\ndisplacement = 0.05\n",
        "", ""}},
      {"cutting",
       {"", kCases + "cutting_ks02.toml",
        "--set packing.width=120 --set packing.height=60 --set test.cut_depth=10 "
        "--set test.cut_length=20"}},
      {"ucs_failure",
       {"",
        kCases + "ucs_failure.toml",
        "--set packing.width=60 --set packing.height=120",
        {{"static", "--set test.method=quasi_static"}}}},
      {"brazilian",
       {"",
        kCases + "brazilian.toml",
        "--set packing.width=60 --set packing.height=60",
        {{"static", "--set test.method=quasi_static"}}}},
  };
  return s;
}

// What each command needs besides the case.
const std::map<std::string, std::string>& command_args() {
  static const std::map<std::string, std::string> a = {
      {"static", ""},
      {"explicit", "--quiet"},
      {"crosscheck", "--quiet"},
      {"sweep", "--vary bonds.ks_ratio=0.1,0.2 --quiet --no-plot"},
      {"calibrate", "--E 2e9 --nu 0.2"},
      {"compare", "--no-plot"},
  };
  return a;
}

// `bdem --help`'s list: "  NAME: command, command" per test.
std::map<std::string, std::set<std::string>> declared_commands() {
  const bdem_test::CliRun help = bdem_test::run_bdem("--help");
  std::map<std::string, std::set<std::string>> tests;
  std::istringstream in(help.output);
  bool inside = false;
  const std::regex line("^  ([a-z_]+): (.*)$");
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("Loading tests (test.type)", 0) == 0) {
      inside = true;
      continue;
    }
    std::smatch m;
    if (!inside) continue;
    if (l.rfind("    ", 0) == 0) continue; // a test's description
    if (!std::regex_match(l, m, line)) break;
    std::istringstream commands(m[2].str());
    for (std::string c; std::getline(commands, c, ',');)
      tests[m[1]].insert(c.substr(c.find_first_not_of(' ')));
  }
  return tests;
}

} // namespace

TEST(CliCommands, HelpListsEveryCommandOfTheLoadingTests) {
  const auto tests = declared_commands();
  ASSERT_GE(tests.size(), 5u) << bdem_test::run_bdem("--help").output;
  for (const auto& [name, commands] : tests) {
    EXPECT_FALSE(commands.empty()) << name;
    for (const auto& c : commands)
      EXPECT_TRUE(command_args().count(c)) << name << " declares an unknown command '" << c << "'";
  }
  EXPECT_EQ(tests.at("ucs"),
            (std::set<std::string>{"static", "explicit", "crosscheck", "sweep", "calibrate"}));
  EXPECT_EQ(tests.at("punch"), (std::set<std::string>{"static", "compare"}));
  EXPECT_EQ(tests.at("cutting"), (std::set<std::string>{"explicit"}));
  for (const char* t : {"ucs_failure", "brazilian"})
    EXPECT_EQ(tests.at(t), (std::set<std::string>{"static", "explicit"})) << t;
}

TEST(CliCommands, EveryTestRunsWithItsCommandsAndIsRefusedByTheOthers) {
  const fs::path dir = bdem_test::scratch_dir("cli", "commands");
  for (const auto& [name, declared] : declared_commands()) {
    const auto sample = samples().find(name);
    if (sample == samples().end()) {
      ADD_FAILURE() << "no sample case for the registered test '" << name << "': add one here";
      continue;
    }
    fs::path file = sample->second.file;
    if (!sample->second.text.empty()) {
      file = dir / (name + ".toml");
      std::ofstream(file) << sample->second.text;
    }
    const std::string refusal = "test.type = \"" + name + "\": ";
    for (const auto& [command, args] : command_args()) {
      const auto extra = sample->second.command_sets.find(command);
      const std::string sets =
          sample->second.sets +
          (extra == sample->second.command_sets.end() ? "" : " " + extra->second);
      const bdem_test::CliRun r = bdem_test::run_bdem(
          command + " " + file.string() + " " + sets + " --set explicit.max_steps=50 " + args +
          " --out " + (dir / (name + "_" + command)).string());
      if (declared.count(command)) {
        // It runs: to its end, or stopped by the step cap (4), or disagreeing there (5).
        EXPECT_NE(r.status, 2) << name << " with bdem " << command << ":\n" << r.output;
        EXPECT_EQ(r.output.find(refusal), std::string::npos) << r.output;
      } else {
        EXPECT_EQ(r.status, 2) << name << " with bdem " << command << ":\n" << r.output;
        EXPECT_NE(r.output.find(file.string() + ": " + refusal), std::string::npos)
            << name << " with bdem " << command << ":\n"
            << r.output;
      }
    }
  }
}
