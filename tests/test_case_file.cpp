// Case files: defaults, overrides, and every kind of bad input named with its key and place.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include "io/CaseFile.hpp"
#include "io/CaseKeys.hpp"

using namespace bdem;

namespace {
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    parse_case(text, "case.toml", sets);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}
#define EXPECT_HAS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)
} // namespace

TEST(CaseFile, DefaultsAndOverrides) {
  const CaseConfig c = parse_case("[packing]\nN = 30\n[bonds]\nkn = 2e9\n", "dir/my_case.toml",
                                  {"bonds.ks_ratio=0.2", "solver.ordering=amd", "walls.kn=5e8"});
  EXPECT_EQ(c.name, "my_case");
  EXPECT_EQ(c.packing.N, 30);
  EXPECT_EQ(c.rows(), 30);
  EXPECT_DOUBLE_EQ(c.dgap(), 0.2);
  EXPECT_DOUBLE_EQ(c.bonds.kn, 2e9);
  EXPECT_DOUBLE_EQ(c.bonds.ks_ratio, 0.2);
  EXPECT_DOUBLE_EQ(c.wall_kn(), 5e8);
  EXPECT_EQ(c.solver.ordering, "amd");
  EXPECT_EQ(c.bonds.shear_lever, "mid_gap");
  // Integers are accepted for real-valued keys; the wall stiffness defaults to kn.
  const CaseConfig d = parse_case("[bonds]\nkn = 1000000000\n", "x.toml");
  EXPECT_DOUBLE_EQ(d.wall_kn(), 1e9);
}

TEST(CaseFile, UnknownKeyIsNamedWithItsLine) {
  const std::string m = error_of("[packing]\nN = 20\n\n[bonds]\nknn = 1e9\n");
  EXPECT_HAS(m, "case.toml:5");
  EXPECT_HAS(m, "unknown key 'bonds.knn'");
  EXPECT_HAS(error_of("[loading]\nrate = 1\n"), "unknown key 'loading.rate'");
  EXPECT_HAS(error_of("", {"bonds.k=1"}), "unknown key 'bonds.k'");
}

TEST(CaseFile, WrongTypes) {
  EXPECT_HAS(error_of("[packing]\nN = 2.5\n"), "packing.N: expected an integer");
  EXPECT_HAS(error_of("[bonds]\nkn = \"stiff\"\n"), "bonds.kn: expected a number, got a string");
  EXPECT_HAS(error_of("[packing]\ntype = 3\n"), "packing.type: expected a string");
  EXPECT_HAS(error_of("bonds = 3\n"), "unknown key 'bonds'");
}

TEST(CaseFile, OutOfRangeValues) {
  EXPECT_HAS(error_of("[bonds]\nkn = -1e9\n"),
             "case.toml:2: bonds.kn: must be >= 1e-6 (range [1e-6, 1e24]), got -1e+09");
  EXPECT_HAS(error_of("[bonds]\nks_ratio = -0.1\n"), "bonds.ks_ratio: must be >= 0");
  EXPECT_HAS(error_of("[bonds]\ndwr = 1.5\n"), "bonds.dwr: must be <= 1 (range [0, 1])");
  EXPECT_HAS(error_of("[packing]\nN = 1\n"), "packing.N: must be >= 2");
  EXPECT_HAS(error_of("[bonds]\nkn = nan\n"), "bonds.kn: must be a finite number");
  EXPECT_HAS(error_of("[bonds]\ngap = inf\n"), "bonds.gap: must be a finite number");
  EXPECT_HAS(error_of("[walls]\nkn = 0\n"), "walls.kn: must be >= 1e-6");
  EXPECT_HAS(error_of("[test]\ntype = \"triaxial\"\n"), "'triaxial' is not one of: ucs");
  EXPECT_HAS(error_of("", {"bonds.kn=-5"}), "--set: bonds.kn: must be >= 1e-6");
  EXPECT_HAS(error_of("", {"bonds.dwr=nan"}), "--set: bonds.dwr: must be a finite number");
  EXPECT_HAS(error_of("[explicit]\ndamping = 1.0\n"),
             "explicit.damping: must be < 1 (range [0, 1))");
  EXPECT_HAS(error_of("[explicit]\nsafety = 0\n"), "explicit.safety: must be > 0 (range (0, 1])");
  EXPECT_HAS(error_of("[explicit]\ndt = -1\n"), "explicit.dt: must be >= 1e-20");
  EXPECT_HAS(error_of("[explicit]\nmax_steps = 0\n"), "explicit.max_steps: must be >= 1");
  EXPECT_HAS(error_of("[test]\nvelocity = 0\n"), "test.velocity: must be >= 1e-9");
  EXPECT_HAS(error_of("[bonds]\ngap = 0.2\ntarget_cn = 5\n"),
             "bonds.gap and bonds.target_cn both given");
}

// Integers are checked as the 64-bit integers TOML reads, against the key's range: a value
// past the field's type never wraps (rows = 2^32 + 6 once built 6 rows) and a seed keeps all
// its digits (through a double, 2^53 + 1 read as 2^53).
TEST(CaseFile, IntegersAreCheckedWithoutWrappingOrRounding) {
  EXPECT_HAS(error_of("[packing]\nrows = 4294967302\n"),
             "case.toml:2: packing.rows: must be <= 100000 (range [2, 100000]), got 4294967302");
  EXPECT_HAS(error_of("", {"packing.N=9999999999"}),
             "--set: packing.N: must be <= 100000 (range [2, 100000]), got 9999999999");
  EXPECT_HAS(error_of("[explicit]\nmax_steps = 9223372036854775807\n"),
             "explicit.max_steps: must be <= 1000000000000");
  EXPECT_HAS(error_of("[packing]\nseed = -1\n"),
             "packing.seed: must be >= 0 (range [0, 9223372036854775807])");
  EXPECT_EQ(parse_case("[packing]\nseed = 9007199254740993\n", "c.toml").packing.seed,
            9007199254740993L);
  EXPECT_EQ(parse_case("", "c.toml", {"packing.seed=9223372036854775807"}).packing.seed,
            std::numeric_limits<long>::max());
  // Past int64, a number given on --set is an error, not the string it would otherwise be.
  EXPECT_HAS(error_of("", {"packing.seed=99999999999999999999"}),
             "--set: packing.seed: '99999999999999999999' is not a TOML number");
  EXPECT_HAS(error_of("", {"bonds.kn=1e9e9"}), "--set: bonds.kn: '1e9e9' is not a TOML number");
}

// Every number has a sane range, named in the message and in the key's help.
TEST(CaseFile, NumbersOutsideTheirSaneRangeAreRefused) {
  EXPECT_HAS(error_of("[bonds]\nkn = 1e300\n"), "bonds.kn: must be <= 1e24 (range [1e-6, 1e24])");
  EXPECT_HAS(error_of("[packing]\ndiameter = 1e-300\n"), "packing.diameter: must be >= 1e-6");
  EXPECT_HAS(error_of("[loads]\ngravity = 1e300\n"), "loads.gravity: must be <= 1e6");
  EXPECT_HAS(error_of("[bonds]\nks_ratio = 1e300\n"), "bonds.ks_ratio: must be <= 1000");
  EXPECT_HAS(error_of("[test]\ndisplacement = 1e-300\n"), "test.displacement: must be >= 1e-12");
  EXPECT_HAS(error_of("[test]\ncutter_speed = 1e300\n"), "test.cutter_speed: must be <= 10000");
  EXPECT_HAS(error_of("[explicit]\ntolerance = 1\n"), "explicit.tolerance: must be < 1");
  // The wall against the bonds: so stiff that the wall force loses its digits, or so soft
  // that the specimen reads as a mechanism.
  EXPECT_HAS(error_of("[bonds]\nkn = 1e9\n[walls]\nkn = 1e21\n"),
             "walls.kn / bonds.kn = 1e+12: must lie in [1e-6, 1e10]");
  EXPECT_HAS(error_of("[bonds]\nkn = 1e9\n[walls]\nkn = 1e-3\n"), "walls.kn / bonds.kn");
  EXPECT_EQ(error_of("[bonds]\nkn = 1e-3\n[walls]\nkn = 1e7\n"), "");
  const std::string help = case_keys_help();
  EXPECT_HAS(help, "normal stiffness kn (N/m) [1e-6, 1e24]");
  EXPECT_HAS(help, "[0, 9223372036854775807]");
  for (const CaseKey& k : case_key_table())
    if (k.is_number()) {
      ASSERT_TRUE(k.range) << k.path << " has no range";
      EXPECT_LT(k.range->lo, k.range->hi) << k.path << " has an empty range";
    }
}

TEST(CaseFile, MalformedToml) {
  const std::string m = error_of("[packing]\nN = = 3\n");
  EXPECT_HAS(m, "case.toml:2");
  EXPECT_HAS(m, "malformed TOML");
  EXPECT_HAS(error_of("", {"novalue"}), "expected key=value");
}

TEST(CaseFile, StrengthAndContactKeys) {
  const CaseConfig c = parse_case(
      "[bonds]\ntensile_strength = 2e6\nfriction_angle = 30\n[contacts]\nfriction = 0.3\n",
      "case.toml");
  EXPECT_TRUE(c.bonds.breakable());
  EXPECT_TRUE(c.contacts_on()) << "auto: on when bonds can break";
  EXPECT_DOUBLE_EQ(c.contacts.friction, 0.3);
  EXPECT_FALSE(parse_case("", "case.toml").contacts_on());
  EXPECT_TRUE(parse_case("[contacts]\nenabled = \"yes\"\n", "case.toml").contacts_on());
  const CaseConfig again = parse_case(to_toml(c), "again.toml");
  EXPECT_EQ(again.bonds.tensile_strength, c.bonds.tensile_strength);
  EXPECT_EQ(again.bonds.cohesion, c.bonds.cohesion);
  EXPECT_EQ(again.bonds.friction_angle, c.bonds.friction_angle);
  EXPECT_EQ(again.contacts, c.contacts);
  EXPECT_HAS(error_of("[bonds]\nfriction_angle = 90\n"), "bonds.friction_angle");
  EXPECT_HAS(error_of("[bonds]\ncohesion = -1\n"), "bonds.cohesion");
  EXPECT_HAS(error_of("[contacts]\nenabled = \"maybe\"\n"), "contacts.enabled");
  EXPECT_HAS(error_of("[contacts]\nstiffness = 1\n"), "unknown key");
}

TEST(CaseFile, EveryShippedCaseLoads) {
  // The case files under cases/ are documentation users copy: each must load as it is.
  std::size_t n = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(BDEM_SOURCE_DIR) + "/cases")) {
    if (e.path().extension() != ".toml") continue;
    ++n;
    bdem::CaseConfig c;
    EXPECT_NO_THROW(c = bdem::load_case(e.path().string(), {})) << e.path();
    if (c.test.type == "cutting" || c.test.type == "ucs_failure" || c.test.type == "brazilian") {
      EXPECT_TRUE(c.bonds.breakable()) << e.path();
    }
  }
  EXPECT_GE(n, 11u);
}

TEST(CaseFile, StrengthLoadAndStartKeysRoundTrip) {
  // What a checkpoint stores of its case must come back whole (bdem resume runs it).
  const bdem::CaseConfig c = bdem::parse_case(
      "[loads]\ngravity = 9.81\n[test]\ntype = \"brazilian\"\nmax_strain = 0.03\n"
      "post_peak = 0.4\nplaten_friction = 0.2\njaw_width = 12.5\n[explicit]\nstart = \"static\"\n",
      "case.toml");
  EXPECT_EQ(c.loads.gravity, 9.81);
  EXPECT_EQ(c.explicit_.start, "static");
  EXPECT_EQ(c.test.jaw_width, 12.5);
  const bdem::CaseConfig again = bdem::parse_case(bdem::to_toml(c), "again.toml");
  EXPECT_EQ(again.loads, c.loads);
  EXPECT_EQ(again.test, c.test);
  EXPECT_EQ(again.explicit_, c.explicit_);
  EXPECT_HAS(error_of("[test]\njaw_width = 0\n"), "test.jaw_width");
  EXPECT_HAS(error_of("[test]\npost_peak = 1\n"), "test.post_peak");
}

// bonds.law names the bonds' force law (the bonded-disk law by default, so every case without it
// means what it meant); a name that is not a law is refused with the laws there are.
TEST(CaseFile, BondLawIsNamedAndChecked) {
  EXPECT_EQ(parse_case("", "case.toml").bonds.law, "bonded_disk");
  const CaseConfig c = parse_case("[bonds]\nlaw = \"central\"\n", "case.toml");
  EXPECT_EQ(c.bonds.law, "central");
  EXPECT_HAS(to_toml(c), "\n[bonds]\nlaw = \"central\"\n");
  EXPECT_EQ(parse_case(to_toml(c), "again.toml").bonds.law, "central");
  EXPECT_HAS(error_of("[bonds]\nlaw = \"lattice\"\n"),
             "case.toml:2: bonds.law: 'lattice' is not one of: bonded_disk, central");
  EXPECT_HAS(error_of("", {"bonds.law=3"}), "--set: bonds.law: expected a string, got an integer");
}
