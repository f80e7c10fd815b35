#include "solvers/nested_dissection.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>

namespace bdem {
namespace {

struct Dissector {
  const std::vector<long>& ptr;
  const std::vector<long>& adj;
  const std::vector<double>& xy;
  long leaf;
  std::vector<std::int8_t> side; // scratch: -1 outside the current set, 0 left, 1 right
  std::vector<long> out;

  // Orders `nodes` (its contents are consumed) and appends them to out. The recursion is log2(n)
  // deep.
  void order(std::vector<long>& nodes) {
    if (static_cast<long>(nodes.size()) <= leaf) {
      sort_along_longer_axis(nodes);
      out.insert(out.end(), nodes.begin(), nodes.end());
      return;
    }
    const int axis = longer_axis(nodes);
    const auto mid = nodes.begin() + nodes.size() / 2;
    std::nth_element(nodes.begin(), mid, nodes.end(), [&](long a, long b) {
      return xy[2 * a + axis] < xy[2 * b + axis] || (xy[2 * a + axis] == xy[2 * b + axis] && a < b);
    });
    for (auto it = nodes.begin(); it != nodes.end(); ++it)
      side[*it] = it < mid ? 0 : 1;
    // One-sided separators: the nodes of a half that touch the other half. Take the smaller.
    std::vector<long> sep[2];
    for (long v : nodes) {
      for (long k = ptr[v]; k < ptr[v + 1]; ++k) {
        const long w = adj[k];
        if (side[w] >= 0 && side[w] != side[v]) {
          sep[side[v]].push_back(v);
          break;
        }
      }
    }
    const int s = sep[0].size() <= sep[1].size() ? 0 : 1;
    for (long v : sep[s])
      side[v] = 2; // in the separator
    std::vector<long> left, right, separator;
    left.reserve(nodes.size() / 2 + 1);
    right.reserve(nodes.size() / 2 + 1);
    for (long v : nodes)
      (side[v] == 0 ? left : side[v] == 1 ? right : separator).push_back(v);
    for (long v : nodes)
      side[v] = -1;
    std::vector<long>().swap(nodes);
    if (left.empty() || right.empty()) { // degenerate geometry (all on one point): no split
      left.insert(left.end(), right.begin(), right.end());
      left.insert(left.end(), separator.begin(), separator.end());
      sort_along_longer_axis(left);
      out.insert(out.end(), left.begin(), left.end());
      return;
    }
    order(left);
    order(right);
    sort_along_longer_axis(separator);
    out.insert(out.end(), separator.begin(), separator.end());
  }

  // 0 when the nodes' bounding box is at least as wide as it is tall, else 1.
  int longer_axis(const std::vector<long>& v) const {
    double lo[2] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    double hi[2] = {-lo[0], -lo[1]};
    for (long n : v)
      for (int a = 0; a < 2; ++a) {
        lo[a] = std::min(lo[a], xy[2 * n + a]);
        hi[a] = std::max(hi[a], xy[2 * n + a]);
      }
    return (hi[0] - lo[0]) >= (hi[1] - lo[1]) ? 0 : 1;
  }

  void sort_along_longer_axis(std::vector<long>& v) const {
    if (v.size() < 2) return;
    const int a = longer_axis(v), b = 1 - a;
    std::sort(v.begin(), v.end(), [&](long p, long q) {
      if (xy[2 * p + a] != xy[2 * q + a]) return xy[2 * p + a] < xy[2 * q + a];
      if (xy[2 * p + b] != xy[2 * q + b]) return xy[2 * p + b] < xy[2 * q + b];
      return p < q;
    });
  }
};

} // namespace

std::vector<long> geometric_nested_dissection(const std::vector<long>& adj_ptr,
                                              const std::vector<long>& adj,
                                              const std::vector<double>& xy, long leaf_size) {
  const long n = static_cast<long>(adj_ptr.size()) - 1;
  Dissector d{adj_ptr, adj, xy, std::max(1L, leaf_size), std::vector<std::int8_t>(n, -1), {}};
  d.out.reserve(n);
  std::vector<long> all(n);
  for (long v = 0; v < n; ++v)
    all[v] = v;
  d.order(all);
  return d.out;
}

} // namespace bdem
