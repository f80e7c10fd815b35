#include "assembly/assemble_general.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "assembly/assemble_stiffness.hpp"

namespace bdem {

namespace {
// Calls f(ids, a, Kt, ld) for every tuple of every interaction with its tangent.
template <class F>
void for_each_tangent(const std::vector<std::unique_ptr<Interaction>>& all, int nc, F f) {
  std::vector<std::int32_t> ids;
  std::vector<double> Kt;
  for (const auto& in : all) {
    if (in->layout().components != nc)
      throw std::invalid_argument("assemble_general: the " + in->style() +
                                  " interaction's layout is not the unknowns'");
    const auto arity = static_cast<std::size_t>(in->max_arity());
    ids.resize(arity);
    Kt.resize(arity * arity * static_cast<std::size_t>(nc * nc));
    for (std::size_t k = 0; k < in->size(); ++k) {
      const int a = in->particles(k, ids.data());
      in->tangent(k, Kt.data());
      f(ids.data(), a, Kt.data(), a * nc);
    }
  }
}

bool block_is_zero(const double* Kt, int ld, int row0, int col0, int nc) {
  for (int c = 0; c < nc; ++c)
    for (int r = 0; r < nc; ++r)
      if (Kt[(col0 + c) * ld + row0 + r] != 0) return false;
  return true;
}
} // namespace

// Two passes over the tangents: the particle pattern (column particle -> row particles, from the
// blocks that are not zero), then the values, each block added at its rows' place in the
// column. Unknown indices increase with particle ids, so each column's rows come out sorted.
SparseMatrix assemble_general(const Model& m, const DofMap& dofs) {
  const auto all = model_interactions(m);
  const int nc = dofs.components();
  const std::size_t n = m.particles.size();
  std::vector<std::pair<std::int32_t, std::int32_t>> blocks; // (column particle, row particle)
  for_each_tangent(all, nc, [&](const std::int32_t* ids, int a, const double* Kt, int ld) {
    for (int x = 0; x < a; ++x)
      for (int y = 0; y < a; ++y)
        if (!block_is_zero(Kt, ld, y * nc, x * nc, nc)) blocks.emplace_back(ids[x], ids[y]);
  });
  std::sort(blocks.begin(), blocks.end());
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  std::vector<long> bptr(n + 1, 0); // column particle -> its row particles in `blocks`
  for (const auto& b : blocks)
    ++bptr[b.first + 1];
  for (std::size_t p = 0; p < n; ++p)
    bptr[p + 1] += bptr[p];
  // Per (column particle, row particle): the offset of the row particle's unknowns in each of
  // the column particle's columns.
  std::vector<long> offset(blocks.size());
  std::vector<long> rows_of(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    long off = 0;
    for (long e = bptr[p]; e < bptr[p + 1]; ++e) {
      offset[e] = off;
      off += dofs.count(static_cast<std::size_t>(blocks[e].second));
    }
    rows_of[p] = off;
  }
  SparseMatrix K;
  K.n = dofs.size();
  K.colptr.assign(K.n + 1, 0);
  for (std::size_t p = 0; p < n; ++p)
    for (int k = 0; k < dofs.count(p); ++k)
      K.colptr[dofs.first(p) + k + 1] = rows_of[p];
  for (long c = 0; c < K.n; ++c)
    K.colptr[c + 1] += K.colptr[c];
  K.rowind.resize(K.colptr.back());
  K.values.assign(K.colptr.back(), 0.0);
  for (std::size_t p = 0; p < n; ++p)
    for (int k = 0; k < dofs.count(p); ++k) {
      long pos = K.colptr[dofs.first(p) + k];
      for (long e = bptr[p]; e < bptr[p + 1]; ++e) {
        const auto q = static_cast<std::size_t>(blocks[e].second);
        for (int l = 0; l < dofs.count(q); ++l)
          K.rowind[pos++] = dofs.first(q) + l;
      }
    }
  const auto find = [&](std::int32_t p, std::int32_t q) {
    const auto first = blocks.begin() + bptr[p], last = blocks.begin() + bptr[p + 1];
    return offset[std::lower_bound(first, last, std::make_pair(p, q)) - blocks.begin()];
  };
  for_each_tangent(all, nc, [&](const std::int32_t* ids, int a, const double* Kt, int ld) {
    for (int x = 0; x < a; ++x) {
      const auto p = static_cast<std::size_t>(ids[x]);
      for (int y = 0; y < a; ++y) {
        if (block_is_zero(Kt, ld, y * nc, x * nc, nc)) continue;
        const auto q = static_cast<std::size_t>(ids[y]);
        const long off = find(ids[x], ids[y]);
        int k = 0;
        for (int cp = 0; cp < nc; ++cp) {
          if (!dofs.active(p, cp)) continue;
          long pos = K.colptr[dofs.first(p) + k] + off;
          for (int cq = 0; cq < nc; ++cq)
            if (dofs.active(q, cq)) K.values[pos++] += Kt[(x * nc + cp) * ld + y * nc + cq];
          ++k;
        }
      }
    }
  });
  return K;
}

} // namespace bdem
