#include "assembly/BlockRows.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "assembly/assemble_stiffness.hpp"

namespace bdem {

BlockRowAssembler::BlockRowAssembler(const Model& model, const DofMap& dofs)
    : model_(model), dofs_(dofs), bs_(dofs.block_size()) {
  const std::size_t n = model.particles.size();
  for (int c = 0; c < dofs.components(); ++c)
    if (dofs.unknown_components() >> c & 1u) comp_.push_back(c);
  interactions_ = model_interactions(model);
  const auto& interactions = interactions_;
  for (const auto& in : interactions) // its consumers take K as symmetric
    require_symmetric(*in, "BlockRowAssembler");
  // Each particle's incident tuples, interaction by interaction (the rows are summed in this
  // order), and its distinct neighbours.
  std::vector<std::int32_t> ids;
  inc_ptr_.assign(interactions.size() * n + 1, 0);
  std::vector<std::int64_t> nbr_count(n + 1, 0);
  for (std::size_t i = 0; i < interactions.size(); ++i) {
    const Interaction& in = *interactions[i];
    if (in.size() >= (std::size_t{1} << 31))
      throw std::length_error("BlockRowAssembler: more than 2^31 tuples");
    ids.resize(static_cast<std::size_t>(in.max_arity()));
    for (std::size_t k = 0; k < in.size(); ++k) {
      const int a = in.particles(k, ids.data());
      for (int x = 0; x < a; ++x) {
        ++inc_ptr_[i * n + ids[x] + 1];
        nbr_count[ids[x] + 1] += a - 1;
      }
    }
  }
  std::partial_sum(inc_ptr_.begin(), inc_ptr_.end(), inc_ptr_.begin());
  std::partial_sum(nbr_count.begin(), nbr_count.end(), nbr_count.begin());
  inc_.resize(inc_ptr_.back());
  std::vector<std::int32_t> all_nbr(nbr_count.back());
  {
    std::vector<std::int64_t> fill(inc_ptr_.begin(), inc_ptr_.end() - 1);
    std::vector<std::int64_t> nfill(nbr_count.begin(), nbr_count.end() - 1);
    for (std::size_t i = 0; i < interactions.size(); ++i) {
      const Interaction& in = *interactions[i];
      ids.resize(static_cast<std::size_t>(in.max_arity()));
      for (std::size_t k = 0; k < in.size(); ++k) {
        const int a = in.particles(k, ids.data());
        for (int x = 0; x < a; ++x) {
          inc_[fill[i * n + ids[x]]++] = static_cast<std::uint32_t>(k);
          for (int y = 0; y < a; ++y)
            if (y != x) all_nbr[nfill[ids[x]]++] = ids[y];
        }
      }
    }
  }
  // Bonds come sorted by (i, j) from find_bonds, which leaves every particle's bonds in the
  // order of its neighbours; a bond list from elsewhere is put in that order here (rows are
  // short), so a row sums its bonds by increasing neighbour.
  const Interaction& bonds = *interactions[0];
  if (bonds.max_arity() == 2) {
    std::int32_t pq[2];
    const auto other = [&](std::size_t p, std::uint32_t k) {
      bonds.particles(k, pq);
      return static_cast<std::size_t>(pq[0]) == p ? pq[1] : pq[0];
    };
    std::vector<std::pair<std::int32_t, std::uint32_t>> tmp;
    for (std::size_t p = 0; p < n; ++p) {
      const auto a = inc_ptr_[p], e = inc_ptr_[p + 1];
      tmp.clear();
      for (auto k = a; k < e; ++k)
        tmp.emplace_back(other(p, inc_[k]), inc_[k]);
      if (std::is_sorted(tmp.begin(), tmp.end())) continue;
      std::sort(tmp.begin(), tmp.end());
      for (auto k = a; k < e; ++k)
        inc_[k] = tmp[k - a].second;
    }
  }
  ptr_.assign(n + 1, 0);
  nbr_.reserve(all_nbr.size());
  for (std::size_t p = 0; p < n; ++p) {
    const auto first = all_nbr.begin() + nbr_count[p], last = all_nbr.begin() + nbr_count[p + 1];
    std::sort(first, last);
    nbr_.insert(nbr_.end(), first, std::unique(first, last));
    ptr_[p + 1] = static_cast<std::int64_t>(nbr_.size());
  }
}

void BlockRowAssembler::row(std::size_t p, double* out) const {
  const int bs = bs_, deg = degree(p), width = bs * (1 + deg), nc = dofs_.components();
  std::fill(out, out + bs * width, 0.0);
  const std::size_t n = blocks();
  const std::int32_t* nb = neighbours(p);
  const auto block_of = [&](std::int32_t q) {
    return q == static_cast<std::int32_t>(p)
               ? 0
               : 1 + static_cast<int>(std::lower_bound(nb, nb + deg, q) - nb);
  };
  // A bond's tuple and tangent fit on the stack; a larger tuple takes the heap.
  std::int32_t ids_here[8];
  double Kt_here[64];
  std::vector<std::int32_t> ids_heap;
  std::vector<double> Kt_heap;
  for (std::size_t i = 0; i < interactions_.size(); ++i) {
    const Interaction& in = *interactions_[i];
    const std::size_t arity = static_cast<std::size_t>(in.max_arity()), m = arity * nc;
    std::int32_t* ids = arity <= 8 ? ids_here : (ids_heap.resize(arity), ids_heap.data());
    double* Kt = m * m <= 64 ? Kt_here : (Kt_heap.resize(m * m), Kt_heap.data());
    for (auto e = inc_ptr_[i * n + p]; e < inc_ptr_[i * n + p + 1]; ++e) {
      const int a = in.particles(inc_[e], ids), ld = a * nc;
      in.tangent(inc_[e], Kt);
      int at = 0; // p's place in the tuple
      while (ids[at] != static_cast<std::int32_t>(p))
        ++at;
      for (int y = 0; y < a; ++y) {
        const int block = block_of(ids[y]);
        for (int r = 0; r < bs; ++r)
          for (int c = 0; c < bs; ++c) // Kt is column-major
            out[r * width + block * bs + c] += Kt[(y * nc + comp_[c]) * ld + at * nc + comp_[r]];
      }
    }
  }
  // Unknowns only: a pinned or eliminated DOF's row and column are not part of the system.
  const auto q_of = [&](int block) {
    return block == 0 ? p : static_cast<std::size_t>(nbr_[ptr_[p] + block - 1]);
  };
  for (int r = 0; r < bs; ++r)
    for (int block = 0; block <= deg; ++block)
      for (int c = 0; c < bs; ++c)
        if (!dofs_.active(p, comp_[r]) || !dofs_.active(q_of(block), comp_[c]))
          out[r * width + block * bs + c] = 0.0;
}

} // namespace bdem
