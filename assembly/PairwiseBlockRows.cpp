#include "assembly/PairwiseBlockRows.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace bdem {

PairwiseBlockRows::PairwiseBlockRows(const Model& m, const DofMap& dofs, double kt)
    : m_(m), dofs_(dofs), kn_(m.law.kn), kt_(kt), walls_(m.walls, m.wall_contacts, m.layout) {
  const std::size_t n = m.particles.size(), nb = m.bonds.size();
  if (!m.particles.is_3d() || m.bonds.nz.size() != nb || dofs.components() != 3)
    throw std::invalid_argument("PairwiseBlockRows: a 3D model of points (ux, uy, uz)");
  if (!(kn_ > 0) || !(kt_ >= 0))
    throw std::invalid_argument("PairwiseBlockRows: kn > 0 and kt >= 0 keep it semi-definite");
  // Each particle's (neighbour, bond) pairs, sorted by neighbour; a pair bonded twice counts as
  // one neighbour whose blocks sum both bonds (row() walks the bonds of the entry's run).
  std::vector<std::int64_t> count(n + 1, 0);
  for (std::size_t b = 0; b < nb; ++b)
    ++count[m.bonds.i[b] + 1], ++count[m.bonds.j[b] + 1];
  std::partial_sum(count.begin(), count.end(), count.begin());
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs(count[n]);
  std::vector<std::int64_t> fill(count.begin(), count.end() - 1);
  for (std::size_t b = 0; b < nb; ++b) {
    const std::int32_t i = m.bonds.i[b], j = m.bonds.j[b];
    if (i == j) throw std::invalid_argument("PairwiseBlockRows: a bond joins a particle to itself");
    pairs[fill[i]++] = {j, static_cast<std::int32_t>(b)};
    pairs[fill[j]++] = {i, static_cast<std::int32_t>(b)};
  }
  ptr_.assign(n + 1, 0);
  bond_of_.resize(pairs.size());
  for (std::size_t p = 0; p < n; ++p) {
    std::sort(pairs.begin() + count[p], pairs.begin() + count[p + 1]);
    for (std::int64_t e = count[p]; e < count[p + 1]; ++e) {
      if (e == count[p] || pairs[e].first != pairs[e - 1].first) {
        nbr_.push_back(pairs[e].first);
        run_.push_back(e);
      }
      bond_of_[e] = pairs[e].second;
    }
    ptr_[p + 1] = static_cast<std::int64_t>(nbr_.size());
  }
  run_.push_back(static_cast<std::int64_t>(pairs.size()));
  wall_ptr_.assign(n + 1, 0);
  for (const WallContact& c : m.wall_contacts)
    ++wall_ptr_[c.particle + 1];
  std::partial_sum(wall_ptr_.begin(), wall_ptr_.end(), wall_ptr_.begin());
  wall_.resize(m.wall_contacts.size());
  std::vector<std::int64_t> wfill(wall_ptr_.begin(), wall_ptr_.end() - 1);
  for (std::size_t k = 0; k < m.wall_contacts.size(); ++k)
    wall_[wfill[m.wall_contacts[k].particle]++] = static_cast<std::int32_t>(k);
}

void PairwiseBlockRows::row(std::size_t p, double* out) const {
  const int deg = degree(p), width = 3 * (1 + deg);
  std::fill(out, out + 3 * width, 0.0);
  const auto add = [&](int k, const double* B, double sign) { // block k of the row += sign B
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        out[r * width + 3 * k + c] += sign * B[3 * r + c];
  };
  for (std::int64_t e = ptr_[p]; e < ptr_[p + 1]; ++e)
    for (std::int64_t t = run_[e]; t < run_[e + 1]; ++t) {
      const std::size_t b = static_cast<std::size_t>(bond_of_[t]);
      const double nv[3] = {m_.bonds.nx[b], m_.bonds.ny[b], m_.bonds.nz[b]};
      double B[9];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          B[3 * r + c] = (kn_ - kt_) * nv[r] * nv[c] + (r == c ? kt_ : 0.0);
      add(0, B, 1.0);
      add(1 + static_cast<int>(e - ptr_[p]), B, -1.0);
    }
  for (std::int64_t w = wall_ptr_[p]; w < wall_ptr_[p + 1]; ++w) {
    double K[9]; // column-major; kn n n^T is symmetric
    walls_.tangent(static_cast<std::size_t>(wall_[w]), K);
    add(0, K, 1.0);
  }
  // Pinned and eliminated components: zero rows and columns (BlockRowSource's contract).
  for (int r = 0; r < 3; ++r)
    if (!dofs_.active(p, r))
      for (int c = 0; c < width; ++c)
        out[r * width + c] = 0.0;
  for (int k = 0; k <= deg; ++k) {
    const std::size_t q = k == 0 ? p : static_cast<std::size_t>(nbr_[ptr_[p] + k - 1]);
    for (int c = 0; c < 3; ++c)
      if (!dofs_.active(q, c))
        for (int r = 0; r < 3; ++r)
          out[r * width + 3 * k + c] = 0.0;
  }
}

} // namespace bdem
