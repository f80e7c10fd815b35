// The table of case keys (io/CaseKeys) against what is generated from it and what is written
// about it: each key read into its own field and written back, the defaults inside the bounds,
// `bdem static --help` listing every key with its range and default, and docs/case-files.md's
// table giving the same types and defaults.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "io/CaseKeys.hpp"
#include "tests/run_bdem.hpp"

using namespace bdem;

namespace {

// A key's value in --set form, and the field's value it must give.
struct Sample {
  std::string text;
  std::variant<double, std::int64_t, std::string, std::vector<std::string>> value;
};

std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string t = buf;
  if (t.find_first_of(".e") == std::string::npos) t += ".0";
  return t;
}

std::string toml_list(const std::vector<std::string>& v) {
  std::string t = "[";
  for (std::size_t k = 0; k < v.size(); ++k)
    t += (k ? ", \"" : "\"") + v[k] + "\"";
  return t + "]";
}

// A value well inside the key's bounds and, for a choice, another than the default; the few
// keys whose values have a form of their own are named.
Sample sample(const CaseKey& k) {
  if (k.path == "packing.file") return {"\"/data/packing.csv\"", std::string("/data/packing.csv")};
  if (k.path == "bonds.pairs") return {"\"/data/pairs.csv\"", std::string("/data/pairs.csv")};
  if (k.path == "compare.lines") {
    const std::vector<std::string> lines = {"y=1.5", "x=-2"};
    return {toml_list(lines), lines};
  }
  if (k.range) {
    const double lo = k.range->lo, hi = k.range->hi, t = 0.37;
    const double v =
        lo > 0 ? std::pow(10.0, std::log10(lo) + t * (std::log10(hi / lo))) : lo + t * (hi - lo);
    return {exact(v), v};
  }
  if (k.irange) {
    const std::int64_t v = k.irange->lo + (k.irange->hi - k.irange->lo) / 3;
    return {std::to_string(v), v};
  }
  if (k.is_list()) return {toml_list(k.choices), k.choices};
  const CaseConfig defaults;
  const std::string& now = std::get<CaseField<std::string>>(k.field).of_const(defaults);
  for (const auto& c : k.choices)
    if (c != now) return {"\"" + c + "\"", c};
  ADD_FAILURE() << k.path << ": no value other than the default to try";
  return {"\"" + now + "\"", now};
}

// What a key needs of the others to be read and written: the packing's own keys are written for
// its type only, and the largest radius may not fall below the smallest.
std::vector<std::string> context(const CaseKey& k) {
  if (k.path == "packing.file") return {"packing.type=file"};
  if (k.path == "bonds.pairs") return {"packing.type=file", "packing.file=\"/data/packing.csv\""};
  if (k.path == "packing.rmax") return {"packing.type=random", "packing.rmin=1e-6"};
  // The quasi-static method is the strength tests'.
  if (k.path == "test.method") return {"test.type=ucs_failure"};
  // The cubic lattice's counts are its own; plane strain is the 3D UCS's.
  for (const char* p : {"packing.nx", "packing.ny", "packing.nz", "test.plane"})
    if (k.path == p) return {"packing.type=cubic"};
  for (const char* p :
       {"packing.width", "packing.height", "packing.rmin", "packing.seed", "packing.fraction"})
    if (k.path == p) return {"packing.type=random"};
  return {};
}

bool field_equals(const CaseKey& k, const CaseConfig& a, const CaseConfig& b) {
  return std::visit([&](const auto& f) { return f.of_const(a) == f.of_const(b); }, k.field);
}

// The field's value, as the sample's type.
decltype(Sample::value) field_value(const CaseKey& k, const CaseConfig& c) {
  return std::visit(
      [&](const auto& f) -> decltype(Sample::value) {
        const auto& v = f.of_const(c);
        using T = std::remove_cvref_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::optional<double>>)
          return v ? *v : std::nan("");
        else if constexpr (std::is_integral_v<T>)
          return std::int64_t{v};
        else
          return v;
      },
      k.field);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace

// Each key, given alone (with its context), lands in its own field and nowhere else; the
// written case reads back to the same value, and writing that again changes nothing.
TEST(CaseKeys, EveryKeyIsReadIntoItsFieldAndWrittenBack) {
  const CaseConfig defaults;
  for (const CaseKey& k : case_key_table()) {
    const Sample s = sample(k);
    std::vector<std::string> sets = context(k);
    sets.push_back(k.path + "=" + s.text);
    CaseConfig read;
    ASSERT_NO_THROW(read = parse_case("", "/cases/case.toml", sets)) << k.path << "=" << s.text;
    EXPECT_TRUE(field_value(k, read) == s.value) << k.path << " was not read into its field";
    EXPECT_FALSE(field_equals(k, read, defaults)) << k.path << ": the sample is the default";
    for (const CaseKey& other : case_key_table()) {
      bool in_context = false;
      for (const auto& c : sets)
        in_context = in_context || c.rfind(other.path + "=", 0) == 0;
      if (!in_context) {
        EXPECT_TRUE(field_equals(other, read, defaults))
            << "setting " << k.path << " changed " << other.path;
      }
    }
    const std::string written = to_toml(read);
    const CaseConfig back = parse_case(written, "written.toml");
    EXPECT_TRUE(field_equals(k, back, read)) << k.path << " did not come back:\n" << written;
    EXPECT_EQ(to_toml(back), written) << k.path;
    // The unknown-key check knows exactly the table's keys.
    EXPECT_THROW(parse_case("", "case.toml", {k.path + "x=1"}), CaseError) << k.path;
  }
}

// Every default that is the field's own value lies within its key's bounds or choices (the
// reader never checks a default: nothing reads it).
TEST(CaseKeys, DefaultsLieWithinTheirBounds) {
  const CaseConfig defaults;
  for (const CaseKey& k : case_key_table()) {
    if (!k.default_text.empty()) continue; // optional, or following from other keys
    std::visit(
        [&](const auto& f) {
          const auto& v = f.of_const(defaults);
          using T = std::remove_cvref_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) {
            EXPECT_TRUE(k.range->holds(v))
                << k.path << " = " << v << " outside " << k.range->text();
          } else if constexpr (std::is_integral_v<T>) {
            EXPECT_TRUE(v >= k.irange->lo && v <= k.irange->hi) << k.path;
          } else if constexpr (std::is_same_v<T, std::string>) {
            EXPECT_TRUE(k.choices.empty() ||
                        std::find(k.choices.begin(), k.choices.end(), v) != k.choices.end())
                << k.path << " = " << v;
          } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
            for (const auto& e : v)
              EXPECT_TRUE(k.choices.empty() ||
                          std::find(k.choices.begin(), k.choices.end(), e) != k.choices.end())
                  << k.path << " holds " << e;
          } else {
            ADD_FAILURE() << k.path << " is optional without a stated default";
          }
        },
        k.field);
  }
  // And the case of all defaults, written out, is one the reader accepts, for every packing.
  for (const char* type : {"triangle", "random", "file", "cubic"}) {
    CaseConfig c;
    c.packing.type = type;
    c.packing.file = "/data/packing.csv";
    EXPECT_NO_THROW(parse_case(to_toml(c), "defaults.toml")) << type << ":\n" << to_toml(c);
  }
}

// `bdem static --help` (the binary, as a user sees it) gives each key on a line of its own with
// its help, its range or choices, and its default.
TEST(CaseKeys, HelpListsEveryKeyWithItsBoundsAndDefault) {
  const bdem_test::CliRun r = bdem_test::run_bdem("static --help");
  ASSERT_EQ(r.status, 0) << r.output;
  std::map<std::string, std::string> lines;
  std::istringstream in(r.output);
  for (std::string line; std::getline(in, line);) {
    const auto b = line.find_first_not_of(' ');
    if (b == std::string::npos) continue;
    lines[line.substr(b, line.find(' ', b) - b)] = line;
  }
  for (const CaseKey& k : case_key_table()) {
    ASSERT_TRUE(lines.count(k.path)) << k.path << " is not in --help:\n" << r.output;
    const std::string& line = lines[k.path];
    std::string bounds = k.range ? k.range->text() : k.irange ? k.irange->text() : "";
    if (!k.choices.empty()) {
      bounds = "[";
      for (std::size_t c = 0; c < k.choices.size(); ++c)
        bounds += (c ? "|" : "") + k.choices[c];
      bounds += "]";
    }
    for (const std::string& part : {k.help, bounds, "default " + k.default_plain()})
      EXPECT_NE(line.find(part), std::string::npos) << k.path << ": no '" << part << "' in\n"
                                                    << line;
  }
}

// docs/case-files.md's table of keys: the table's keys in its order, each with the type and
// default the table gives (the meaning column is the docs' own).
TEST(CaseKeys, DocsTableMatchesTheTable) {
  const std::string docs = std::string(BDEM_SOURCE_DIR) + "/docs/case-files.md";
  std::istringstream in(slurp(docs));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells; // key, type, default (the meaning may hold " | ")
    std::size_t at = 2;
    for (int c = 0; c < 3; ++c) {
      const auto bar = line.find(" | ", at);
      if (bar == std::string::npos) break;
      cells.push_back(line.substr(at, bar - at));
      at = bar + 3;
    }
    rows.push_back(cells);
  }
  const auto& keys = case_key_table();
  ASSERT_EQ(rows.size(), keys.size()) << docs << ": one row a key";
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::vector<std::string> want = {"`" + keys[k].path + "`", keys[k].type_markdown(),
                                           keys[k].default_markdown()};
    EXPECT_EQ(rows[k], want) << docs << " row " << k + 1 << " should begin\n| " << want[0] << " | "
                             << want[1] << " | " << want[2] << " | ";
  }
}
