// A rank's part of a model (cut_part) holds what the rank needs and nothing twice: every
// particle is owned by exactly one rank, a part has every bond of its owned particles and the
// ghosts at their other ends, the owned particles' wall contacts, and their DOFs as in the whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "assembly/DofMap.hpp"
#include "model/Partition.hpp"
#include "model/RandomPacking.hpp"
#include "model/TrianglePacking.hpp"
#include "partition/parts.hpp"
#include "tests/ThreadRanks.hpp"
#include "tests/builders.hpp"
#include "tests/param_name.hpp"

using namespace bdem;

namespace {

using Pair = std::pair<std::int64_t, std::int64_t>;

template <class MakePart>
void check_parts(const Model& whole, const DofMap& dofs, int ranks, MakePart make_part) {
  const std::size_t n = whole.particles.size();
  std::vector<int> owner(n, -1);
  std::size_t bonds_written = 0, contacts = 0;
  for (int r = 0; r < ranks; ++r) {
    const Model part = make_part(r);
    const Partition& P = part.part;
    ASSERT_TRUE(P.active());
    EXPECT_EQ(P.particles, static_cast<std::int64_t>(n));
    ASSERT_EQ(P.global_id.size(), part.particles.size());
    EXPECT_EQ(part.owned(), P.owned);
    for (std::size_t k = 0; k < P.owned; ++k) {
      EXPECT_EQ(owner[P.global_id[k]], -1) << "particle " << P.global_id[k] << " owned twice";
      owner[P.global_id[k]] = r;
    }
    for (std::size_t k = 0; k < part.particles.size(); ++k) {
      const auto g = P.global_id[k];
      EXPECT_EQ(part.particles.x[k], whole.particles.x[g]);
      EXPECT_EQ(part.particles.y[k], whole.particles.y[g]);
      EXPECT_EQ(part.particles.radius[k], whole.particles.radius[g]);
      EXPECT_EQ(part.particles.mass[k], whole.particles.mass[g]);
    }
    // The part's bonds, in whole ids, are exactly the whole's bonds with an owned end.
    std::set<std::int64_t> mine(P.global_id.begin(), P.global_id.begin() + P.owned);
    std::set<Pair> expected, got;
    std::set<std::int64_t> needed_ghosts;
    for (std::size_t b = 0; b < whole.bonds.size(); ++b) {
      const bool oi = mine.count(whole.bonds.i[b]) > 0, oj = mine.count(whole.bonds.j[b]) > 0;
      if (!oi && !oj) continue;
      expected.insert({whole.bonds.i[b], whole.bonds.j[b]});
      if (!oi) needed_ghosts.insert(whole.bonds.i[b]);
      if (!oj) needed_ghosts.insert(whole.bonds.j[b]);
    }
    for (std::size_t b = 0; b < part.bonds.size(); ++b) {
      got.insert({P.global_id[part.bonds.i[b]], P.global_id[part.bonds.j[b]]});
      if (static_cast<std::size_t>(part.bonds.i[b]) < P.owned) ++bonds_written;
    }
    // The same bonds, oriented as in the whole model (the pairs above are ordered i, j).
    for (std::size_t b = 0; b < part.bonds.size(); ++b)
      EXPECT_LT(P.global_id[part.bonds.i[b]], P.global_id[part.bonds.j[b]]);
    EXPECT_EQ(got, expected);
    EXPECT_EQ(got.size(), part.bonds.size()) << "a bond is held twice";
    EXPECT_EQ(std::set<std::int64_t>(P.global_id.begin() + P.owned, P.global_id.end()),
              needed_ghosts);
    for (const auto& c : part.wall_contacts) {
      EXPECT_LT(static_cast<std::size_t>(c.particle), P.owned) << "a ghost's wall contact";
      ++contacts;
    }
    const DofMap pd = part_dofs(dofs, P);
    for (std::size_t k = 0; k < part.particles.size(); ++k)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(pd.active(k, c), dofs.active(P.global_id[k], c));
  }
  EXPECT_EQ(std::count(owner.begin(), owner.end(), -1), 0) << "a particle no rank owns";
  EXPECT_EQ(bonds_written, whole.bonds.size()) << "each bond is written by one rank";
  EXPECT_EQ(contacts, whole.wall_contacts.size());
}

} // namespace

TEST(Partition, EveryParticleAndBondBelongsToExactlyOneRank) {
  const Model lattice = test::triangle_model(30, 1.01, 0.2, 0.5);
  const DofMap dofs = test::pinned_dofs(lattice, true, {{7, 0}, {7, 2}});
  for (int ranks : {1, 2, 3, 7})
    check_parts(lattice, dofs, ranks, [&](int r) { return cut_part(lattice, r, ranks); });
  const Model random = test::random_ucs_model();
  ASSERT_GT(random.wall_contacts.size(), 10u);
  const DofMap rdofs = test::pinned_dofs(random, true, {{0, 0}});
  for (int ranks : {2, 5})
    check_parts(random, rdofs, ranks, [&](int r) { return cut_part(random, r, ranks); });
}

// The lattice built by parts, without the whole, is the whole lattice cut: the same disks under
// the same ids, every bond once (whole bond count = the ranks' counts added up), with one and
// three neighbour shells, on grids of 2 x 1 up to 3 x 2 blocks and on a tall specimen.
// Parameters: disks a row, rows, dGap / d.
class LatticeBuiltByParts : public testing::TestWithParam<std::tuple<int, int, double>> {};

TEST_P(LatticeBuiltByParts, IsTheWholeLatticeCut) {
  const auto [n, rows, gap] = GetParam();
  const TrianglePacking t = test::triangle(n, rows);
  const Model whole = test::bonded_lattice(t, gap);
  const DofMap dofs = test::free_dofs(whole);
  for (int ranks : {1, 2, 3, 4, 6}) {
    std::int64_t bonds = 0;
    check_parts(whole, dofs, ranks, [&](int r) {
      Model part = lattice_part(t, gap * t.diameter, r, ranks);
      bonds += part.part.bonds;
      EXPECT_EQ(part.part.bounds.xmax, t.width());
      EXPECT_DOUBLE_EQ(part.part.bounds.ymax, disk_bounds(whole.particles).ymax);
      return part;
    });
    EXPECT_EQ(bonds, static_cast<std::int64_t>(whole.bonds.size())) << n << " " << ranks;
  }
}

INSTANTIATE_TEST_SUITE_P(Partition, LatticeBuiltByParts,
                         testing::Values(std::tuple{30, 30, 0.01}, std::tuple{40, 40, 0.01},
                                         std::tuple{30, 30, 1.01}, std::tuple{12, 41, 0.2}),
                         [](const auto& i) {
                           // (no structured binding: its commas would split the macro's arguments)
                           const std::string shape = std::to_string(std::get<0>(i.param)) + "x" +
                                                     std::to_string(std::get<1>(i.param));
                           return test::param_name(shape, {{"gap_over_d", std::get<2>(i.param)}});
                         });

TEST(Partition, OnePartOfOneHoldsTheWholeModelWithoutGhosts) {
  const Model m = test::triangle_model(10, 0.01, 0.0, 0.0);
  const Model part = cut_part(m, 0, 1);
  EXPECT_EQ(part.part.owned, m.particles.size());
  EXPECT_EQ(part.particles.size(), m.particles.size());
  EXPECT_EQ(part.bonds.size(), m.bonds.size());
}

// Any packing's particles, bonded by parts (particles_part): the same disks under their ids in
// the whole packing, every bond of the whole network once, on grids of 2 x 1 up to 3 x 2 blocks.
TEST(Partition, PackingBondedByPartsIsTheWholeNetworkCut) {
  Model random = test::random_ucs_model();
  random.walls.clear(); // the parts have none yet: the test sets them on the parts
  random.wall_contacts.clear();
  const DofMap dofs = test::free_dofs(random);
  for (int ranks : {1, 2, 3, 4, 6}) {
    std::int64_t bonds = 0;
    check_parts(random, dofs, ranks, [&](int r) {
      Model part = particles_part(random.particles, 1.0, r, ranks);
      bonds += part.part.bonds;
      EXPECT_EQ(part.part.bounds.xmin, disk_bounds(random.particles).xmin);
      return part;
    });
    EXPECT_EQ(bonds, static_cast<std::int64_t>(random.bonds.size())) << ranks;
  }
}

namespace {
// Parts are equal when they hold the same disks under the same ids in the same order, and the
// same bonds with the same geometry.
void expect_same_part(const Model& a, const Model& b, int rank) {
  SCOPED_TRACE("rank " + std::to_string(rank));
  EXPECT_EQ(a.part.global_id, b.part.global_id);
  EXPECT_EQ(a.part.owned, b.part.owned);
  EXPECT_EQ(a.part.particles, b.part.particles);
  EXPECT_EQ(a.part.bonds, b.part.bonds);
  EXPECT_EQ(a.part.bounds.xmin, b.part.bounds.xmin);
  EXPECT_EQ(a.part.bounds.ymax, b.part.bounds.ymax);
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.y, b.particles.y);
  EXPECT_EQ(a.particles.inertia, b.particles.inertia);
  EXPECT_EQ(a.bonds.i, b.bonds.i);
  EXPECT_EQ(a.bonds.j, b.bonds.j);
  EXPECT_EQ(a.bonds.length, b.bonds.length);
}
} // namespace

// A packing built by the ranks together (each holding the disks of its strips) and bonded by
// parts gives each rank the part particles_part cuts from the whole packing.
TEST(Partition, PackingSpreadOverRanksGivesTheSameParts) {
  RandomPacking r;
  r.width = 500, r.height = 300;
  r.seed = 4;
  const Particles whole = r.build();
  for (int ranks : {2, 3, 4}) {
    std::vector<Model> parts(ranks);
    test::ThreadRanks::run(
        ranks, [&](Exchange& ex) { parts[ex.rank()] = piece_part(r.build_piece(ex), 1.0, ex); });
    for (int q = 0; q < ranks; ++q)
      expect_same_part(parts[q], particles_part(whole, 1.0, q, ranks), q);
  }
}

// The dGap of a CN target found over the ranks' pieces is the one found on the whole packing:
// random disks (every gap distinct) and the lattice (shells of equal gaps, taken or left whole).
// Parameters: the lattice (else the random disks), the contact number.
class ContactNumberTarget : public testing::TestWithParam<std::tuple<bool, double>> {};

TEST_P(ContactNumberTarget, OverRanksFindsTheSameGap) {
  const auto [on_lattice, cn] = GetParam();
  RandomPacking r;
  r.width = 400, r.height = 350;
  const TrianglePacking t = test::triangle(15, 14);
  const Particles whole = on_lattice ? t.build() : r.build();
  const GapForContactNumber serial = gap_for_contact_number(whole, cn);
  for (int ranks : {1, 2, 3}) {
    std::vector<GapForContactNumber> got(ranks);
    test::ThreadRanks::run(ranks, [&](Exchange& ex) {
      const PackingPiece piece = on_lattice ? t.build_piece(ex.rank(), ex.ranks())
                                            : slice_piece(whole, ex.rank(), ex.ranks());
      got[ex.rank()] = gap_for_contact_number(piece, cn, ex);
    });
    for (const GapForContactNumber& g : got) {
      EXPECT_EQ(g.gap, serial.gap) << "CN " << cn << ", " << ranks << " ranks";
      EXPECT_EQ(g.cn, serial.cn);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Partition, ContactNumberTarget,
                         testing::Values(std::tuple{false, 4.5}, std::tuple{false, 5.7},
                                         std::tuple{true, 6.0}, std::tuple{true, 9.0}),
                         [](const auto& i) {
                           return test::param_name(std::get<0>(i.param) ? "lattice" : "random",
                                                   {{"cn", std::get<1>(i.param)}});
                         });

// A lattice piece is that slice of the whole lattice, bit for bit.
TEST(Partition, LatticePieceIsASliceOfTheLattice) {
  const TrianglePacking t = test::triangle(7, 5);
  const Particles whole = t.build();
  for (int ranks : {1, 2, 3, 7}) {
    std::size_t seen = 0;
    for (int q = 0; q < ranks; ++q) {
      const PackingPiece a = t.build_piece(q, ranks), b = slice_piece(whole, q, ranks);
      EXPECT_EQ(a.total, static_cast<std::int64_t>(whole.size()));
      EXPECT_EQ(a.id, b.id);
      EXPECT_EQ(a.particles.x, b.particles.x);
      EXPECT_EQ(a.particles.y, b.particles.y);
      EXPECT_EQ(a.particles.mass, b.particles.mass);
      seen += a.id.size();
    }
    EXPECT_EQ(seen, whole.size());
  }
}
