#include "assembly/BlockRows.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace bdem {

BlockRowAssembler::BlockRowAssembler(const Model& model, const DofMap& dofs)
    : model_(model), dofs_(dofs), bs_(dofs.rotations() ? 3 : 2) {
  const std::size_t n = model.particles.size();
  const Bonds& B = model.bonds;
  if (B.size() >= (std::size_t{1} << 31))
    throw std::length_error("BlockRowAssembler: more than 2^31 bonds");
  ptr_.assign(n + 1, 0);
  for (std::size_t b = 0; b < B.size(); ++b)
    ++ptr_[B.i[b] + 1], ++ptr_[B.j[b] + 1];
  std::partial_sum(ptr_.begin(), ptr_.end(), ptr_.begin());
  nbr_.resize(ptr_.back());
  bond_.resize(ptr_.back());
  std::vector<std::int64_t> fill(ptr_.begin(), ptr_.end() - 1);
  for (std::size_t b = 0; b < B.size(); ++b) {
    const auto k = fill[B.i[b]]++, l = fill[B.j[b]]++;
    nbr_[k] = B.j[b], bond_[k] = static_cast<std::uint32_t>(b);
    nbr_[l] = B.i[b], bond_[l] = static_cast<std::uint32_t>(b);
  }
  // Bonds come sorted by (i, j) from find_bonds, which makes every row sorted already; a bond
  // list from elsewhere is sorted here (rows are short).
  std::vector<std::pair<std::int32_t, std::uint32_t>> tmp;
  for (std::size_t p = 0; p < n; ++p) {
    const auto a = ptr_[p], e = ptr_[p + 1];
    if (std::is_sorted(nbr_.begin() + a, nbr_.begin() + e)) continue;
    tmp.clear();
    for (auto k = a; k < e; ++k)
      tmp.emplace_back(nbr_[k], bond_[k]);
    std::sort(tmp.begin(), tmp.end());
    for (auto k = a; k < e; ++k)
      nbr_[k] = tmp[k - a].first, bond_[k] = tmp[k - a].second;
  }
  walls_ = model.wall_contacts;
  std::stable_sort(walls_.begin(), walls_.end(), [](const WallContact& a, const WallContact& b) {
    return a.particle < b.particle;
  });
}

void BlockRowAssembler::row(std::size_t p, double* out) const {
  const int bs = bs_, deg = degree(p), width = bs * (1 + deg);
  std::fill(out, out + bs * width, 0.0);
  const BondLaw law(model_.law);
  const Bonds& B = model_.bonds;
  const auto add = [&](int block, const double* K6, int row0, int col0) {
    for (int r = 0; r < bs; ++r)
      for (int c = 0; c < bs; ++c) // K6 is 6x6 column-major
        out[r * width + block * bs + c] += K6[(col0 + c) * 6 + row0 + r];
  };
  for (int k = 0; k < deg; ++k) {
    const auto b = bond_[ptr_[p] + k];
    const Matrix6 Kb = law.stiffness(model_.frame(b));
    const int op = static_cast<std::size_t>(B.i[b]) == p ? 0 : 3, oq = 3 - op;
    add(0, Kb.data(), op, op);
    add(1 + k, Kb.data(), op, oq);
  }
  const auto first = std::lower_bound(walls_.begin(), walls_.end(), static_cast<int>(p),
                                      [](const WallContact& c, int q) { return c.particle < q; });
  for (auto it = first; it != walls_.end() && it->particle == static_cast<int>(p); ++it) {
    const Wall& w = model_.walls[it->wall];
    double Kw[36];
    wall_spring_stiffness(w, Kw);
    add(0, Kw, 0, 0);
  }
  // Unknowns only: a pinned or eliminated DOF's row and column are not part of the system.
  const auto q_of = [&](int block) {
    return block == 0 ? p : static_cast<std::size_t>(nbr_[ptr_[p] + block - 1]);
  };
  for (int r = 0; r < bs; ++r)
    for (int block = 0; block <= deg; ++block)
      for (int c = 0; c < bs; ++c)
        if (!dofs_.active(p, r) || !dofs_.active(q_of(block), c))
          out[r * width + block * bs + c] = 0.0;
}

} // namespace bdem
