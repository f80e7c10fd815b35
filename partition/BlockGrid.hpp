#pragma once
// What the ways of building a rank's part share (model/ only): the grid of the ranks' blocks
// over the specimen, and the part formed from a rank's candidate disks.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "model/Model.hpp"
#include "model/Particles.hpp"

namespace bdem {

/// px x py = ranks with blocks closest to square on a width x height specimen.
std::pair<int, int> block_grid(int ranks, double width, double height);

/// Rank r's block is column r % px, row r / px of a px x py grid over the bounds `b`: blocks
/// split x and y evenly; a point on a boundary goes to the upper block. A rank's halo is
/// everything within `reach` of its block.
struct BlockGrid {
  Bounds b;
  int px, py;
  double reach;

  static BlockGrid over(const Bounds& b, int ranks, double reach) {
    const auto [px, py] = block_grid(ranks, b.width(), b.height());
    return {b, px, py, reach};
  }
  int column(double x) const {
    return std::clamp(static_cast<int>((x - b.xmin) / b.width() * px), 0, px - 1);
  }
  int row(double y) const {
    return std::clamp(static_cast<int>((y - b.ymin) / b.height() * py), 0, py - 1);
  }
  int owner(double x, double y) const { return row(y) * px + column(x); }
  /// Whether (x, y), owned by another rank, is in rank q's halo.
  bool near(int q, double x, double y) const {
    const int bx = q % px, by = q / px;
    const double x0 = b.xmin + b.width() * bx / px, x1 = b.xmin + b.width() * (bx + 1) / px;
    const double y0 = b.ymin + b.height() * by / py, y1 = b.ymin + b.height() * (by + 1) / py;
    return x > x0 - reach && x < x1 + reach && y > y0 - reach && y < y1 + reach;
  }
  /// Calls f(q) for every rank q other than the owner whose halo holds (x, y).
  template <class F>
  void for_each_near(double x, double y, F&& f) const {
    const int own = owner(x, y);
    const int c0 = std::max(0, column(x - reach) - 1), c1 = std::min(px - 1, column(x + reach) + 1);
    const int r0 = std::max(0, row(y - reach) - 1), r1 = std::min(py - 1, row(y + reach) + 1);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
        if (const int q = r * px + c; q != own && near(q, x, y)) f(q);
  }
};

/// A rank's part from its candidate disks (`ids` their whole ids; the first `owned` are the
/// rank's, each group in whole-id order; the others lie within a bond of the owned ones): the
/// bonds among them with an owned end, the ghosts those reach, renumbered owned first. Bonds point
/// from the smaller whole id to the larger, as find_bonds orients the whole model's.
Model part_from_candidates(const Particles& cand, const std::vector<std::int64_t>& ids,
                           std::size_t owned, double dgap);

} // namespace bdem
