// bonds.pairs: bonds given as id pairs are Eq. 12's bonds, field for field, when they are Eq. 12's
// pairs (a random packing's and a 3D lattice's); the file's bad lines are named; a case with them
// builds the model Eq. 12 builds, and rattler removal renumbers them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "drivers/build_model.hpp"
#include "io/BondPairsFile.hpp"
#include "io/CaseFile.hpp"
#include "model/BondPairs.hpp"
#include "model/RandomPacking.hpp"
#include "tests/hdf5_read.hpp"

using namespace bdem;
namespace fs = std::filesystem;

namespace {

void expect_same_bonds(const Bonds& a, const Bonds& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.i, b.i);
  EXPECT_EQ(a.j, b.j);
  EXPECT_EQ(a.nx, b.nx); // to the bit
  EXPECT_EQ(a.ny, b.ny);
  EXPECT_EQ(a.nz, b.nz);
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ(a.gap, b.gap);
}

Particles small_random() {
  RandomPacking r;
  r.width = r.height = 200;
  return r.build();
}

class BondPairsFile : public h5read::ScratchFolderTest {
protected:
  BondPairsFile() : ScratchFolderTest("bdem_bond_pairs_") {}
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = base_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string error_of(const std::string& text, std::size_t particles = 10) {
    const std::string path = write("pairs.csv", text);
    try {
      read_bond_pairs(path, particles);
    } catch (const CaseError& e) {
      return e.what();
    }
    ADD_FAILURE() << "read without error:\n" << text;
    return {};
  }
};

} // namespace

TEST(BondPairs, Eq12sPairsGiveEq12sBondsToTheBit) {
  const Particles p = small_random();
  const Bonds rule = find_bonds(p, 1.0);
  ASSERT_GT(rule.size(), p.size());
  expect_same_bonds(bonds_of_pairs(p, pairs_of(rule)), rule);
}

TEST(BondPairs, SpheresTakeTheirZ) {
  Particles p;
  for (int k = 0; k < 4; ++k)
    p.add_sphere(k % 2, (k / 2) % 2, 0.5 * k, 0.5, 1000);
  const Bonds rule = find_bonds(p, 0.3);
  ASSERT_GT(rule.size(), 0u);
  expect_same_bonds(bonds_of_pairs(p, pairs_of(rule)), rule);
}

TEST(BondPairs, PairsOutOfOrderAreRefused) {
  const Particles p = small_random();
  EXPECT_THROW(bonds_of_pairs(p, {{2, 1}}), std::invalid_argument);
  EXPECT_THROW(bonds_of_pairs(p, {{1, 2}, {1, 2}}), std::invalid_argument);
  EXPECT_THROW(bonds_of_pairs(p, {{0, static_cast<std::int32_t>(p.size())}}),
               std::invalid_argument);
}

TEST(BondPairs, DroppingParticlesRenumbersThePairsLeft) {
  const std::vector<BondPair> pairs = {{0, 1}, {0, 3}, {1, 2}, {2, 4}, {3, 4}};
  // 1 and 4 go: 0, 2, 3 become 0, 1, 2; of the pairs only (0, 3) keeps both ends.
  EXPECT_EQ(pairs_without(pairs, 5, {1, 4}), (std::vector<BondPair>{{0, 2}}));
  EXPECT_EQ(pairs_without(pairs, 5, {1}), (std::vector<BondPair>{{0, 2}, {1, 3}, {2, 3}}));
  EXPECT_EQ(pairs_without(pairs, 5, {}), pairs);
}

TEST_F(BondPairsFile, ReadsEitherWayRoundSortedWithHeaderAndComments) {
  const std::string path = write("p.csv", "i,j\n# a comment\n\n3, 1\n0,2\n 1 , 0 \n");
  EXPECT_EQ(read_bond_pairs(path, 4), (std::vector<BondPair>{{0, 1}, {0, 2}, {1, 3}}));
}

TEST_F(BondPairsFile, BadLinesAreNamed) {
  const std::string p = (base_ / "pairs.csv").string();
  EXPECT_EQ(error_of("0,1\n2,2\n"), p + ":2: pair (2, 2) bonds particle 2 to itself");
  EXPECT_EQ(error_of("0,1\n1,10\n"), p + ":2: particle id 10 out of range: the packing has 10 "
                                         "particles (ids 0 to 9)");
  EXPECT_EQ(error_of("0,1\n-1,3\n"), p + ":2: particle id -1 out of range: the packing has 10 "
                                         "particles (ids 0 to 9)");
  EXPECT_EQ(error_of("0,1\n2,3\n1,0\n"), p + ":3: pair (0, 1) repeats line 1 (in either order)");
  EXPECT_EQ(error_of("0,1\n2;3\n"), p + ":2: '2;3' is not two ids \"i, j\"");
  EXPECT_EQ(error_of("0,1\n2,3.0\n"), p + ":2: '3.0' is not an integer particle id");
  EXPECT_EQ(error_of("0,1,2\n"), p + ":1: '0,1,2' is not two ids \"i, j\"");
  EXPECT_EQ(error_of("i,j\n# none\n"), p + ": the bonds.pairs file holds no pairs");
  const std::string several = error_of("1,1\n0,1\n0,99\n1,0\n");
  EXPECT_NE(several.find(p + ": 3 bad pairs, the first:"), std::string::npos) << several;
  EXPECT_NE(several.find(p + ":4: pair (0, 1) repeats line 2"), std::string::npos) << several;
}

TEST_F(BondPairsFile, ACaseWithEq12sPairsBuildsEq12sModelAndRemovesRattlers) {
  // A random packing written as a packing file; its Eq. 12 network at dGap 1 m as pairs.
  const Particles p = small_random();
  std::ofstream disks(base_ / "disks.csv");
  disks.precision(17);
  for (std::size_t k = 0; k < p.size(); ++k)
    disks << p.x[k] << "," << p.y[k] << "," << p.radius[k] << "\n";
  disks.close();
  CaseConfig rule = parse_case("[packing]\ntype = \"file\"\nfile = \"disks.csv\"\n"
                               "[bonds]\ngap = 1.0\n",
                               (base_ / "rule.toml").string());
  const Model by_rule = build_model(rule);
  ASSERT_GT(by_rule.rattlers_removed, 0u); // a random packing has its loose disks
  // The pairs before rattler removal: Eq. 12 on the file's disks, in the file's ids.
  const Bonds all = find_bonds(build_packing(rule.packing, rule.rows()), 1.0);
  std::string text = "i,j\n";
  for (std::size_t k = 0; k < all.size(); ++k)
    text += std::to_string(all.j[k]) + "," + std::to_string(all.i[k]) + "\n"; // reversed
  write("pairs.csv", text);
  const CaseConfig given = parse_case("[packing]\ntype = \"file\"\nfile = \"disks.csv\"\n"
                                      "[bonds]\npairs = \"pairs.csv\"\n",
                                      (base_ / "given.toml").string());
  EXPECT_EQ(given.bonds.pairs, (base_ / "pairs.csv").string());
  const Model by_pairs = build_model(given);
  EXPECT_EQ(by_pairs.rattlers_removed, by_rule.rattlers_removed);
  EXPECT_EQ(by_pairs.particles.x, by_rule.particles.x);
  EXPECT_EQ(by_pairs.bond_gap, 0.0);
  expect_same_bonds(by_pairs.bonds, by_rule.bonds);
  // What the pairs refuse with them.
  EXPECT_THROW(parse_case("[packing]\ntype = \"file\"\nfile = \"disks.csv\"\n"
                          "[bonds]\npairs = \"pairs.csv\"\ntarget_cn = 4.0\n",
                          (base_ / "x.toml").string()),
               CaseError);
  EXPECT_THROW(parse_case("[bonds]\npairs = \"pairs.csv\"\n", (base_ / "x.toml").string()),
               CaseError);
}
