#pragma once
// Geometric nested dissection of the node graph (George 1973; the coordinate-bisection form of
// Miller, Teng, Thurston and Vavasis): split the nodes (particles) at the median of the longer
// extent, order both halves recursively, the separator last. Nodes know where they are
// (SymmetricMatrix::node_xy), so the split needs no graph partitioner, and on a lattice each
// separator is one row or column of particles: close to the optimal fill of a 2D grid, in
// O(E log n).
#include <vector>

namespace bdem {

/// adj_ptr/adj: symmetric adjacency of the nodes (CSR, no self loops needed); xy: 2 per node.
/// Returns the elimination order: perm[k] = node eliminated k-th.
std::vector<long> geometric_nested_dissection(const std::vector<long>& adj_ptr,
                                              const std::vector<long>& adj,
                                              const std::vector<double>& xy, long leaf_size = 64);

} // namespace bdem
