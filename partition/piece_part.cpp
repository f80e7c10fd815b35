// Parts, and the dGap of a contact-number target, from a packing whose disks are spread over the
// ranks (PackingPiece): no rank ever holds the whole packing or its bond network.
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "partition/BlockGrid.hpp"
#include "model/Bonds.hpp"
#include "model/Partition.hpp"
#include "partition/parts.hpp"

namespace bdem {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr int kFields = 6; // a disk on its way to a block: x, y, r, mass, inertia, id

struct Extent {
  Bounds bounds;
  double rmax;
};

Extent extent(const PackingPiece& piece, Exchange& ex) {
  double rmax = -inf;
  for (double r : piece.particles.radius)
    rmax = std::max(rmax, r);
  const Bounds b = piece_bounds(piece, ex);
  return {b, ex.max(rmax)};
}

struct Candidates {
  Particles disks;
  std::vector<std::int64_t> ids;
  std::size_t owned = 0;
};

// Every disk to the rank owning its block and to each rank whose halo holds it; on arrival the
// owned disks first, then the halo's, each in id order (as particles_part has them).
Candidates gather_blocks(const PackingPiece& piece, const BlockGrid& grid, Exchange& ex) {
  const Particles& p = piece.particles;
  std::vector<std::vector<double>> to(ex.ranks());
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto send = [&](int q) {
      to[q].insert(to[q].end(), {p.x[k], p.y[k], p.radius[k], p.mass[k], p.inertia[k],
                                 static_cast<double>(piece.id[k])});
    };
    send(grid.owner(p.x[k], p.y[k]));
    grid.for_each_near(p.x[k], p.y[k], send);
  }
  const std::vector<std::vector<double>> from = ex.alltoallv(to);
  to.clear();
  struct Row {
    std::int64_t id;
    bool near;
    const double* v;
  };
  std::vector<Row> rows;
  for (const auto& f : from)
    for (std::size_t m = 0; m < f.size(); m += kFields)
      rows.push_back(
          {static_cast<std::int64_t>(f[m + 5]), grid.owner(f[m], f[m + 1]) != ex.rank(), &f[m]});
  std::sort(rows.begin(), rows.end(),
            [](const Row& a, const Row& b) { return a.near != b.near ? b.near : a.id < b.id; });
  Candidates c;
  Particles& d = c.disks;
  d.reserve(rows.size());
  for (const Row& row : rows) {
    d.x.push_back(row.v[0]), d.y.push_back(row.v[1]), d.radius.push_back(row.v[2]);
    d.mass.push_back(row.v[3]), d.inertia.push_back(row.v[4]);
    c.ids.push_back(row.id);
    c.owned += !row.near;
  }
  return c;
}

// Doubles in an unsigned order that sorts as they do, so that the k-th smallest can be found by
// bisection on bits: exact, 64 reductions, whatever the values.
std::uint64_t ordered(double v) {
  const auto u = std::bit_cast<std::uint64_t>(v);
  return u >> 63 ? ~u : u | (std::uint64_t{1} << 63);
}
double from_ordered(std::uint64_t k) {
  return std::bit_cast<double>(k >> 63 ? k & ~(std::uint64_t{1} << 63) : ~k);
}

} // namespace

Bounds piece_bounds(const PackingPiece& piece, Exchange& ex) {
  const Bounds mine = disk_bounds(piece.particles); // +-inf when the piece is empty
  double v[4] = {-mine.xmin, mine.xmax, -mine.ymin, mine.ymax};
  ex.max(v, 4);
  return {-v[0], v[1], -v[2], v[3]};
}

Model piece_part(const PackingPiece& piece, double dgap, Exchange& ex) {
  if (piece.total == 0) throw std::invalid_argument("no particles to distribute");
  const Extent e = extent(piece, ex);
  // A bond spans at most 2 Rmax + dgap between centres: that far around the block is the halo.
  const BlockGrid grid = BlockGrid::over(e.bounds, ex.ranks(), 2 * e.rmax + std::max(dgap, 0.0));
  const Candidates c = gather_blocks(piece, grid, ex);
  Model part = part_from_candidates(c.disks, c.ids, c.owned, dgap);
  Partition& P = part.part;
  P.particles = piece.total;
  P.bounds = e.bounds;
  P.rank = ex.rank();
  P.ranks = ex.ranks();
  return part;
}

GapForContactNumber gap_for_contact_number(const PackingPiece& piece, double target_cn,
                                           Exchange& ex) {
  const auto n = static_cast<std::size_t>(piece.total);
  if (n < 2) throw std::invalid_argument("bonds.target_cn: the packing has fewer than 2 particles");
  const auto k = static_cast<std::size_t>(std::llround(target_cn * static_cast<double>(n) / 2));
  if (k == 0) throw std::invalid_argument("bonds.target_cn: asks for no bonds at all");
  double dmean = 0;
  for (double r : piece.particles.radius)
    dmean += 2 * r / static_cast<double>(n);
  dmean = ex.sum(dmean);
  const Extent e = extent(piece, ex);
  // The gaps of the pairs whose smaller id this rank owns, each once over all ranks, computed as
  // find_bonds computes them on the whole packing (from the smaller id's disk).
  std::vector<double> gaps;
  const auto search = [&](double g) {
    const Candidates c =
        gather_blocks(piece, BlockGrid::over(e.bounds, ex.ranks(), 2 * e.rmax + g), ex);
    const Bonds b = find_bonds(c.disks, g);
    gaps.clear();
    for (std::size_t m = 0; m < b.size(); ++m) {
      std::size_t s = b.i[m], t = b.j[m];
      if (c.ids[s] > c.ids[t]) std::swap(s, t);
      if (s >= c.owned) continue;
      const double dx = c.disks.x[t] - c.disks.x[s], dy = c.disks.y[t] - c.disks.y[s];
      const double gap = std::sqrt(dx * dx + dy * dy) - c.disks.radius[s] - c.disks.radius[t];
      if (gap < g) gaps.push_back(gap);
    }
    std::sort(gaps.begin(), gaps.end());
    return static_cast<std::size_t>(ex.sum(static_cast<double>(gaps.size())));
  };
  // Grow the search threshold until it holds at least k + 1 pairs (the +1 decides ties).
  double g = 0.01 * dmean;
  std::size_t pairs = search(g);
  for (int doubling = 0; pairs <= k; ++doubling) {
    if (doubling > 12)
      throw std::invalid_argument("bonds.target_cn: " + std::to_string(target_cn) +
                                  " needs pairs farther apart than 40 mean diameters");
    g *= 2;
    pairs = search(g);
  }
  const auto count_below = [&](double v, bool inclusive) { // over all ranks
    const auto it = inclusive ? std::upper_bound(gaps.begin(), gaps.end(), v)
                              : std::lower_bound(gaps.begin(), gaps.end(), v);
    return static_cast<std::size_t>(ex.sum(static_cast<double>(it - gaps.begin())));
  };
  // The k-th smallest gap: the least key with at least k gaps at or below it (between the keys
  // of -inf and +inf: no NaN, whose comparisons would break the order).
  std::uint64_t lo_key = ordered(-inf), hi_key = ordered(inf);
  while (lo_key < hi_key) {
    const std::uint64_t mid = lo_key + (hi_key - lo_key) / 2;
    if (count_below(from_ordered(mid), true) >= k)
      hi_key = mid;
    else
      lo_key = mid + 1;
  }
  GapTies t;
  t.pairs = pairs;
  t.at = from_ordered(lo_key);
  const double tie = gap_tie(dmean);
  t.lo = count_below(t.at - tie, false);
  t.hi = count_below(t.at + tie, true);
  // The gaps next to the group's ends: the largest below a value, the smallest at or above it.
  const auto last_below = [&](double v, bool inclusive) {
    const auto it = inclusive ? std::upper_bound(gaps.begin(), gaps.end(), v)
                              : std::lower_bound(gaps.begin(), gaps.end(), v);
    return ex.max(it == gaps.begin() ? -inf : *(it - 1));
  };
  const auto first_above = [&](double v, bool inclusive) {
    const auto it = inclusive ? std::upper_bound(gaps.begin(), gaps.end(), v)
                              : std::lower_bound(gaps.begin(), gaps.end(), v);
    return -ex.max(it == gaps.end() ? -inf : -*it);
  };
  t.before_lo = last_below(t.at - tie, false);
  t.at_lo = first_above(t.at - tie, false);
  t.last_in = last_below(t.at + tie, true);
  t.after_hi = first_above(t.at + tie, true);
  return choose_gap(n, k, t, g, dmean);
}

PackingPiece slice_piece(const Particles& whole, int rank, int ranks) {
  const std::size_t n = whole.size();
  const std::size_t k0 = n * rank / ranks, k1 = n * (rank + 1) / ranks;
  PackingPiece piece;
  piece.total = static_cast<std::int64_t>(n);
  piece.particles.reserve(k1 - k0);
  for (std::size_t k = k0; k < k1; ++k) {
    piece.particles.copy_from(whole, k);
    piece.id.push_back(static_cast<std::int64_t>(k));
  }
  return piece;
}

} // namespace bdem
