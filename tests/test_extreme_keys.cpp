// Every numeric key of the case schema at extreme values (0, negative, 1e-300, 1e300, huge
// integers, inf and nan), run by the command that reads it on a small model. Each run must end
// in one of the ways a user can trust: refused (exit 2) with the key named; solved (exit 0)
// with every number in summary.json finite; or stopped with a message (exit 3: cannot be
// solved, 4: explicit.max_steps). Values the case reader refuses are checked in process (the
// reader is what exit 2 reports, as tests/test_cli.cpp shows); the rest run the real binary.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <unistd.h>

#include "io/CaseFile.hpp"
#include "io/CaseKeys.hpp"
#include "tests/run_bdem.hpp"

namespace fs = std::filesystem;
using namespace bdem;

namespace {
using bdem_test::CliRun;
CliRun bdem_run(const std::string& args) {
  return bdem_test::run_bdem(args);
}

std::string source(const std::string& rel) {
  return std::string(BDEM_SOURCE_DIR) + "/" + rel;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A small model per command: the case file, the command and the --set that shrink it.
struct Base {
  std::string command, file;
  std::vector<std::string> sets;
};
const std::map<std::string, Base>& bases() {
  static const std::map<std::string, Base> b = {
      {"static", {"static", "cases/ucs_t20.toml", {"packing.N=6"}}},
      {"random", {"static", "cases/random_2000.toml", {"packing.width=150", "packing.height=150"}}},
      {"cubic",
       {"static", "cases/dlsm_ucs.toml", {"packing.nx=4", "packing.ny=4", "packing.nz=4"}}},
      {"punch", {"static", "cases/punch_t100.toml", {"packing.N=8", "test.punch_width=40"}}},
      {"compare", {"compare", "cases/punch_t100.toml", {"packing.N=8", "test.punch_width=40"}}},
      {"explicit",
       {"explicit", "cases/ucs_t20.toml", {"packing.N=6", "explicit.max_steps=200", "--quiet"}}},
      {"failure",
       {"explicit",
        "cases/ucs_failure.toml",
        {"packing.width=40", "packing.height=80", "explicit.max_steps=200", "--quiet"}}},
      {"quasi_static",
       {"static",
        "cases/ucs_failure.toml",
        {"packing.width=40", "packing.height=80", "test.method=quasi_static"}}},
      {"brazilian",
       {"explicit",
        "cases/brazilian.toml",
        {"packing.width=60", "packing.height=60", "explicit.max_steps=200", "--quiet"}}},
      {"cutting",
       {"explicit",
        "cases/cutting_ks02.toml",
        {"packing.width=80", "packing.height=40", "test.cut_depth=6", "test.cut_length=30",
         "explicit.max_steps=200", "--quiet"}}},
  };
  return b;
}

// Which small model reads each numeric key. A key missing here fails Table.CoversEveryKey.
const std::map<std::string, std::string>& reader_of() {
  static const std::map<std::string, std::string> r = {
      {"packing.N", "static"},
      {"packing.rows", "static"},
      {"packing.diameter", "static"},
      {"packing.density", "static"},
      {"packing.nx", "cubic"},
      {"packing.ny", "cubic"},
      {"packing.nz", "cubic"},
      {"packing.width", "random"},
      {"packing.height", "random"},
      {"packing.rmin", "random"},
      {"packing.rmax", "random"},
      {"packing.seed", "random"},
      {"packing.fraction", "random"},
      {"bonds.gap", "static"},
      {"bonds.target_cn", "random"},
      {"bonds.kn", "static"},
      {"bonds.ks_ratio", "static"},
      {"bonds.dwr", "static"},
      {"bonds.tensile_strength", "failure"},
      {"bonds.cohesion", "failure"},
      {"bonds.friction_angle", "failure"},
      {"contacts.kn", "failure"},
      {"contacts.ks_ratio", "failure"},
      {"contacts.friction", "failure"},
      {"contacts.skin", "failure"},
      {"walls.kn", "static"},
      {"loads.gravity", "static"},
      {"test.displacement", "static"},
      {"test.velocity", "explicit"},
      {"test.punch_width", "punch"},
      {"test.punch_center", "punch"},
      {"test.cut_depth", "cutting"},
      {"test.cutter_angle", "cutting"},
      {"test.cutter_speed", "cutting"},
      {"test.cut_length", "cutting"},
      {"test.max_strain", "failure"},
      {"test.post_peak", "failure"},
      {"test.max_events", "quasi_static"},
      {"test.refactor_rank", "quasi_static"},
      {"test.platen_friction", "failure"},
      {"test.jaw_width", "brazilian"},
      {"fem.element_size", "compare"},
      {"explicit.damping", "explicit"},
      {"explicit.safety", "explicit"},
      {"explicit.dt", "explicit"},
      {"explicit.tolerance", "explicit"},
      {"explicit.max_steps", "explicit"},
  };
  return r;
}

const std::vector<std::string> kNumberExtremes = {"0",      "-1",  "1e-300", "-1e-300", "1e300",
                                                  "-1e300", "inf", "-inf",   "nan"};
const std::vector<std::string> kIntegerExtremes = {
    "0",          "-1",          "2147483647",          "2147483648",           "4294967302",
    "9999999999", "-2147483649", "9223372036854775807", "-9223372036854775808", "1e300",
    "inf",        "nan"};

// Every number anywhere in the summary is finite.
void expect_all_finite(const nlohmann::json& j, const std::string& path, const std::string& row) {
  if (j.is_number_float()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << row << ": summary " << path << " = " << j;
  } else if (j.is_object()) {
    for (const auto& [k, v] : j.items())
      expect_all_finite(v, path + "." + k, row);
  } else if (j.is_array()) {
    for (std::size_t k = 0; k < j.size(); ++k)
      expect_all_finite(j[k], path + "[" + std::to_string(k) + "]", row);
  }
}

// One row: `key = value` on the key's small model.
void check_row(const std::string& key, const std::string& value, const fs::path& scratch) {
  const Base& base = bases().at(reader_of().at(key));
  const std::string row = base.command + " " + base.file + " " + key + "=" + value;
  std::vector<std::string> sets;
  std::string args = base.command + " " + source(base.file);
  for (const auto& s : base.sets) {
    if (s.rfind("--", 0) == 0) {
      args += " " + s;
      continue;
    }
    if (s.substr(0, s.find('=')) == key) continue; // the row's value replaces the base's
    sets.push_back(s);
    args += " --set " + s;
  }
  sets.push_back(key + "=" + value);
  args += " --set " + key + "=" + value;
  // The reader first, in process: a refusal must name the key.
  try {
    parse_case(slurp(source(base.file)), source(base.file), sets);
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << row << ": " << e.what();
    return;
  }
  const fs::path out = scratch / "out";
  fs::remove_all(out);
  const CliRun r = bdem_run(args + " --out " + out.string());
  switch (r.status) {
  case 0: {
    const fs::path summary = out / "summary.json";
    ASSERT_TRUE(fs::exists(summary)) << row << ": exit 0 without a summary\n" << r.output;
    const nlohmann::json j = nlohmann::json::parse(slurp(summary.string()));
    expect_all_finite(j, "", row);
    return;
  }
  case 2:
    EXPECT_NE(r.output.find(key), std::string::npos) << row << ": exit 2 without the key\n"
                                                     << r.output;
    return;
  case 3:
  case 4:
    EXPECT_NE(r.output.find_first_not_of(" \n"), std::string::npos) << row << ": no message";
    return;
  default:
    ADD_FAILURE() << row << ": exit " << r.status << "\n" << r.output;
  }
}

fs::path scratch_dir(const std::string& name) {
  return bdem_test::scratch_dir("extreme", name);
}
} // namespace

TEST(ExtremeKeys, TableCoversEveryNumericKey) {
  for (const CaseKey& k : case_key_table())
    if (k.is_number() || k.is_integer()) {
      EXPECT_TRUE(reader_of().count(k.path)) << k.path << " has no row in the table";
    }
}

TEST(ExtremeKeys, EveryNumericKeyAtExtremeValues) {
  const fs::path d = scratch_dir("values");
  for (const CaseKey& k : case_key_table()) {
    if (!(k.is_number() || k.is_integer()) || !reader_of().count(k.path)) continue;
    for (const auto& v : k.is_integer() ? kIntegerExtremes : kNumberExtremes)
      check_row(k.path, v, d);
  }
  fs::remove_all(d);
}

// The ends of each range are accepted and lead to a trusted ending too (the ranges are sane:
// nothing inside them overflows). Upper ends that make a large model rather than a small one
// (integer counts and caps, a random box of 1e6 m: a million disks) are left out.
TEST(ExtremeKeys, EveryNumericKeyAtTheEndsOfItsRange) {
  const fs::path d = scratch_dir("ends");
  auto text = [](double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    std::string t = s.str();
    if (t.find_first_of(".e") == std::string::npos) t += ".0";
    return t;
  };
  for (const CaseKey& k : case_key_table()) {
    if (!(k.is_number() || k.is_integer()) || !reader_of().count(k.path)) continue;
    if (k.is_integer()) {
      check_row(k.path, std::to_string(k.irange->lo), d);
      continue;
    }
    // Half-open ends are refused by the reader, which check_row accepts when it names the key.
    check_row(k.path, text(k.range->lo), d);
    static const std::set<std::string> large = {"packing.width", "packing.height",
                                                "fem.element_size"};
    if (!large.count(k.path)) check_row(k.path, text(k.range->hi), d);
  }
  fs::remove_all(d);
}

// A case path that is not a regular file is refused (a directory once ran the default model,
// a FIFO would wait for a writer, /dev/zero never ends), and so is such a packing.file.
TEST(ExtremeKeys, CasePathsThatAreNotRegularFilesAreRefused) {
  const fs::path d = scratch_dir("paths");
  const std::string fifo = (d / "fifo.toml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::vector<std::pair<std::string, std::string>> paths = {
      {d.string(), "is a directory"},
      {"/dev/zero", "is a device"},
      {"/dev/null", "is a device"},
      {fifo, "is a FIFO"},
      {(d / "missing.toml").string(), "cannot open"}};
  for (const auto& [path, why] : paths) {
    const CliRun r = bdem_run("static " + path + " --out " + (d / "out").string());
    EXPECT_EQ(r.status, 2) << path << ": " << r.output;
    EXPECT_NE(r.output.find(path), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(why), std::string::npos) << r.output;
  }
  for (const std::string& packing : {d.string(), std::string("/dev/zero"), fifo}) {
    std::ofstream(d / "file.toml") << "[packing]\ntype = \"file\"\nfile = \"" << packing << "\"\n";
    const CliRun r = bdem_run("static " + (d / "file.toml").string());
    EXPECT_EQ(r.status, 2) << packing << ": " << r.output;
    EXPECT_NE(r.output.find("packing.file"), std::string::npos) << r.output;
  }
  if (::geteuid() != 0) { // root reads whatever the mode says
    const fs::path locked = d / "locked.toml";
    std::ofstream(locked) << "[packing]\nN = 6\n";
    fs::permissions(locked, fs::perms::none);
    const CliRun r = bdem_run("static " + locked.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("Permission denied"), std::string::npos) << r.output;
  }
  fs::remove_all(d);
}

// A model too big for the machine is refused before anything is allocated, with the estimate
// and the memory there is (N = rows = 1e5 is 1e10 disks; once it ended in std::bad_alloc, and
// rows = 2^32 + 6 built 6 rows).
TEST(ExtremeKeys, ModelsBeyondMemoryAreRefusedWithTheEstimate) {
  const CliRun r = bdem_run("static " + source("cases/ucs_t20.toml") +
                            " --set packing.N=100000 --set packing.rows=100000");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("does not fit in memory"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1e+10 particles"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("GB available"), std::string::npos) << r.output;
  // Bonds from the gap: 33 disks all bonded to each other are 528 bonds, not a refusal.
  const fs::path d = scratch_dir("memory");
  const CliRun dense = bdem_run("static " + source("cases/ucs_t20.toml") +
                                " --set packing.N=6 --set bonds.gap=1e4 --out " + d.string());
  EXPECT_EQ(dense.status, 0) << dense.output;
  fs::remove_all(d);
}

// The seed of a random packing is in summary.json, every digit of it.
TEST(ExtremeKeys, TheSeedIsInTheSummary) {
  const fs::path d = scratch_dir("seed");
  const CliRun r = bdem_run("static " + source("cases/random_2000.toml") +
                            " --set packing.width=150 --set packing.height=150 "
                            "--set packing.seed=9007199254740993 --out " +
                            d.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(slurp((d / "summary.json").string()));
  EXPECT_EQ(j["parameters"]["seed"].get<std::int64_t>(), 9007199254740993LL);
  fs::remove_all(d);
}

// A skin beyond 5 mean diameters is refused with the bound (one the size of the specimen made
// the Verlet list every pair).
TEST(ExtremeKeys, ASkinBeyondTheBoundIsRefused) {
  const CliRun r = bdem_run("explicit " + source("cases/ucs_failure.toml") +
                            " --set packing.width=40 --set packing.height=80 "
                            "--set contacts.skin=100 --quiet");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("contacts.skin = 100 m: must be at most 5 mean disk diameters"),
            std::string::npos)
      << r.output;
}
