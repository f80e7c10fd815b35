// The registries of loading tests and packings (drivers/registry.cpp): they hold exactly the
// names the case reader accepts, each test refuses the commands it does not declare with a
// message naming those it does, and each packing style's estimates agree with what it builds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>

#include "drivers/loading/LoadingTest.hpp"
#include "drivers/packings/PackingStyle.hpp"
#include "io/CaseFile.hpp"
#include "model/Bonds.hpp"

using namespace bdem;

namespace {

// The values the case reader accepts for `key`, from its refusal of one it does not.
std::set<std::string> accepted(const std::string& section, const std::string& key) {
  try {
    parse_case("[" + section + "]\n" + key + " = \"no such style\"\n", "r.toml");
  } catch (const CaseError& e) {
    const std::string m = e.what(), head = "is not one of: ";
    const auto at = m.find(head);
    if (at == std::string::npos) return {"(unexpected message: " + m + ")"};
    std::set<std::string> names;
    std::istringstream list(m.substr(at + head.size()));
    for (std::string n; std::getline(list, n, ',');)
      names.insert(n.substr(n.find_first_not_of(' ')));
    return names;
  }
  return {"(accepted 'no such style')"};
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(Registry, LoadingTestsAreTheNamesTheCaseReaderAccepts) {
  std::set<std::string> registered;
  for (const LoadingTest* t : loading_tests())
    registered.insert(t->name());
  EXPECT_EQ(registered.size(), loading_tests().size()) << "a name registered twice";
  EXPECT_EQ(registered, accepted("test", "type"));
  for (const std::string& name : registered) {
    const CaseConfig c = parse_case("[test]\ntype = \"" + name + "\"\n", "t.toml");
    EXPECT_EQ(find_loading_test(c.test.type).name(), name);
  }
  const std::string unknown = message_of([] { find_loading_test("shear"); });
  EXPECT_NE(unknown.find("test.type: 'shear' is not one of: ucs, punch, cutting"),
            std::string::npos)
      << unknown;
}

TEST(Registry, PackingsAreTheNamesTheCaseReaderAccepts) {
  std::set<std::string> registered;
  for (const PackingStyle* p : packing_styles())
    registered.insert(p->name());
  EXPECT_EQ(registered.size(), packing_styles().size()) << "a name registered twice";
  EXPECT_EQ(registered, accepted("packing", "type"));
  const std::string unknown = message_of([] { find_packing("hexagonal"); });
  EXPECT_NE(unknown.find("packing.type: 'hexagonal' is not one of: triangle, random, file"),
            std::string::npos)
      << unknown;
}

// A command a test does not declare gets its refusal, which names every command it declares;
// the commands it declares get the test.
TEST(Registry, ATestRefusesTheCommandsItDoesNotDeclare) {
  for (const LoadingTest* t : loading_tests()) {
    CaseConfig c = parse_case("[test]\ntype = \"" + t->name() + "\"\n", "t.toml");
    EXPECT_FALSE(t->commands().empty()) << t->name();
    for (Command command : test_commands()) {
      const std::string refusal = message_of([&] { test_for(c, command); });
      if (t->runs(command)) {
        EXPECT_EQ(refusal, "") << t->name() << " with " << command_name(command);
        EXPECT_NE(t->runs_where().find("bdem " + command_name(command)), std::string::npos)
            << t->name() << ": " << t->runs_where();
      } else {
        EXPECT_EQ(refusal, "t.toml: test.type = \"" + t->name() + "\": " + t->runs_where())
            << command_name(command);
      }
    }
  }
}

TEST(Registry, TrianglePackingsEstimatesAreWhatItBuilds) {
  const PackingStyle& s = find_packing("triangle");
  PackingConfig p;
  p.type = "triangle";
  p.N = 9;
  p.diameter = 3;
  for (int rows : {2, 7, 10}) {
    const Particles built = s.build(p, rows);
    EXPECT_EQ(s.particle_estimate(p, rows), static_cast<double>(built.size())) << rows;
    for (double r : built.radius)
      EXPECT_EQ(2 * r, s.mean_diameter(p));
    // Row floor(rows/2) counted from 0 at the bottom: that many distinct heights lie below it.
    std::set<double> below;
    bool on_it = false;
    const double y = s.middle_row_y(p, rows);
    for (double py : built.y) {
      on_it |= std::abs(py - y) < 1e-9;
      if (py < y - 1e-9) below.insert(std::round(py * 1e6));
    }
    EXPECT_TRUE(on_it) << rows;
    EXPECT_EQ(below.size(), static_cast<std::size_t>(rows / 2)) << rows;
    // One rank's part made with its bonds is the whole lattice bonded.
    const std::optional<Model> part = s.part_with_bonds(p, rows, 0.1, 0, 1);
    ASSERT_TRUE(part.has_value());
    EXPECT_EQ(part->part.bonds, static_cast<std::int64_t>(find_bonds(built, 0.1).size()));
  }
  nlohmann::json j = nlohmann::json::object();
  s.describe(p, j);
  EXPECT_TRUE(j.empty()); // N, rows and the diameter make it again
}

TEST(Registry, RandomPackingsEstimatesAreWhatItBuilds) {
  const PackingStyle& s = find_packing("random");
  PackingConfig p;
  p.type = "random";
  p.width = p.height = 400;
  p.seed = 7;
  const Particles built = s.build(p, 0);
  // The count from the solid fraction and the mean squared radius, the mean diameter from the
  // radii's range: both within the sampling noise of about 700 disks.
  EXPECT_NEAR(s.particle_estimate(p, 0) / static_cast<double>(built.size()), 1.0, 0.05);
  double mean_d = 0;
  for (double r : built.radius)
    mean_d += 2 * r / static_cast<double>(built.size());
  EXPECT_NEAR(mean_d / s.mean_diameter(p), 1.0, 0.02);
  EXPECT_TRUE(std::isnan(s.middle_row_y(p, 0))); // no rows
  EXPECT_FALSE(s.part_with_bonds(p, 0, 0.1, 0, 1).has_value());
  nlohmann::json j = nlohmann::json::object();
  s.describe(p, j);
  EXPECT_EQ(j.at("seed"), 7);
  // Bad keys are a case error naming them.
  p.rmin = 300, p.rmax = 300;
  EXPECT_NE(message_of([&] { s.build(p, 0); }).find("packing.width, packing.height"),
            std::string::npos);
}

TEST(Registry, FilePackingsAreCountedOnceRead) {
  const PackingStyle& s = find_packing("file");
  PackingConfig p;
  p.type = "file";
  EXPECT_EQ(s.particle_estimate(p, 0), 0.0);
  EXPECT_EQ(s.mean_diameter(p), 0.0);
  p.file = "/nonexistent/packing.csv";
  EXPECT_NE(message_of([&] { s.build(p, 0); }).find("packing.file"), std::string::npos);
}
