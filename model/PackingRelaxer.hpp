#pragma once
// The overlap relaxation of a random packing (RandomPacking.hpp says what it does and why), on one
// rank or shared by several: the same disks move the same way, bit for bit, on any number of
// ranks and threads.
//
// The disks are kept sorted by strip, then cell row, then cell column (cells at least a pair's
// reach + skin wide; strips are bands of whole cell columns along the box's longer side, up to 32
// of them), so that a strip is a contiguous index range and a pair's disks are neighbours in
// memory. The Verlet list holds every pair (i, j > i) closer than reach + skin when it was built;
// it stays complete until some disk has moved, or grown, by half the skin. A pair's disks lie in
// one strip or in two neighbouring ones, and a pair belongs to the strip of its first disk, so
// strips of one colour (alternating) share no disk: they are swept in parallel (OpenMP).
//
// Ranks own contiguous runs of strips. A rank's last strip reaches into the first cell column of
// the next rank's first strip, which it holds as a halo: the two strips have opposite colours, so
// in each half-sweep exactly one of the two ranks moves that column's disks, and it is handed over
// before the half-sweep and handed back after it. At each rebuild every disk goes to the owner of
// its strip; the ranks' shares, taken in rank order, are the serial order, so the cells fill in
// the serial order too.
#include <cstdint>
#include <vector>

#include "parallel/Exchange.hpp"

namespace bdem {

struct Disk {
  double x, y, r; ///< r: the current, scaled radius
};

class PackingRelaxer {
public:
  /// This rank's share of the `total` disks (their full radii r0 and ids alongside); the ranks'
  /// shares in rank order must be the disks in id order. The box is [0, width] x [0, height];
  /// rmax bounds every full radius.
  PackingRelaxer(double width, double height, double rmax, std::int64_t total, std::vector<Disk> d,
                 std::vector<double> r0, std::vector<std::int64_t> id, Exchange& ex);

  /// Scales the radii to s times full size and pushes disks back inside the box.
  void scale(double s);
  /// Collective. Whether a pair missing from the list may overlap now, at scale s: a missing pair
  /// was at least a skin apart when the list was built, and each of its disks has since moved by
  /// at most the largest displacement and grown by at most (s - s_built) rmax.
  bool stale(double s);
  /// Collective: strips and cells for scale s, disks to their strips' ranks, the pair list.
  void rebuild(double s, double skin);
  /// Collective: one Gauss-Seidel sweep over the pair list; the deepest overlap met on any rank.
  double sweep(double omega, double cap);

  /// The disks this rank holds now (in no particular order), with full radii and ids.
  std::size_t size() const { return owned_; }
  const Disk& disk(std::size_t k) const { return d_[k]; }
  double full_radius(std::size_t k) const { return r0_[k]; }
  std::int64_t id(std::size_t k) const { return id_[k]; }

private:
  void set_geometry(double s);
  void migrate();
  void sort_into_cells();
  void exchange_halo_column();
  void list_pairs();
  double sweep_strip(long ls, double omega, double cap);
  /// The local number of cell (u, v): own strips' cells in the serial order, then the halo
  /// column's; -1 for a cell this rank does not hold.
  long key(long u, long v) const;
  std::vector<double> pack_first_column(bool with_radius) const;

  double width_, height_, rmax_;
  std::int64_t total_;
  Exchange& ex_;
  std::vector<Disk> d_; // owned disks, then the halo column's
  std::vector<double> r0_;
  std::vector<std::int64_t> id_;
  std::size_t owned_ = 0;
  bool built_ = false;
  double s_built_ = 0, skin_ = 0;
  // Geometry of the last rebuild.
  bool by_x_ = true;
  long nu_ = 1, nv_ = 1, cps_ = 1, strips_ = 1;
  long sa_ = 0, sb_ = 0, u_lo_ = 0, u_hi_ = 0, own_cells_ = 0;
  int left_ = -1, right_ = -1;             // the ranks holding strips sa_ - 1 and sb_
  std::vector<int> owner_;                 // of each strip
  std::vector<std::int64_t> start_;        // per local cell
  std::vector<std::int32_t> first_column_; // owned disks in column u_lo_, in cell order
  std::vector<std::int64_t> pstart_;
  std::vector<std::int32_t> pj_;          // the pairs of i: pj_[pstart_[i], pstart_[i + 1])
  std::vector<std::int32_t> strip_begin_; // per own strip
  std::vector<double> xb_, yb_;           // positions when the list was built
  std::vector<std::vector<std::int32_t>> strip_pairs_;
};

} // namespace bdem
