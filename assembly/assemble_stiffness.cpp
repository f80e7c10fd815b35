#include "assembly/assemble_stiffness.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "interactions/law_registry.hpp"
#include "interactions/wall_spring.hpp"

namespace bdem {

std::vector<std::unique_ptr<Interaction>> model_interactions(const Model& m) {
  std::vector<std::unique_ptr<Interaction>> all;
  all.push_back(model_bonds(m));
  all.push_back(std::make_unique<WallSprings>(m.walls, m.wall_contacts, m.layout));
  return all;
}

void require_symmetric(const Interaction& in, const char* who) {
  if (!in.symmetric())
    throw std::invalid_argument(std::string(who) + ": the " + in.style() +
                                " interaction's tangent is not symmetric (bonds.dlsm_shear = "
                                "\"pair\"?); this assembly keeps one triangle: use "
                                "assemble_general and a non-symmetric solver");
}

namespace {
// Calls f(a, b) for every pair a < b of positions in a tuple of `arity` particles, in the order
// the pair slots are kept.
template <class F>
void for_each_pair(int arity, F f) {
  for (int a = 0; a < arity; ++a)
    for (int b = a + 1; b < arity; ++b)
      f(a, b);
}
} // namespace

// Column c of particle p (its k-th unknown) holds: p's own unknowns k.. (the diagonal block's lower
// part), then, for each neighbour q > p (sharing a tuple with p) in increasing order, all of q's
// unknowns. Particle ids increase with unknown indices, so the rows of every column come out
// sorted.
StiffnessAssembler::StiffnessAssembler(const Model& model, const DofMap& dofs)
    : model_(model), dofs_(dofs) {
  const std::size_t n = model.particles.size();
  const auto interactions = model_interactions(model);
  // Every pair of every tuple, as (upper particle, pair number) under its lower particle: CSR.
  std::vector<long> up_ptr(n + 1, 0);
  std::vector<std::int32_t> ids;
  long pairs = 0;
  for (const auto& in : interactions) {
    require_symmetric(*in, "StiffnessAssembler");
    if (in->layout().components != dofs.components())
      throw std::invalid_argument("StiffnessAssembler: the " + in->style() +
                                  " interaction's layout is not the unknowns'");
    ids.resize(static_cast<std::size_t>(in->max_arity()));
    for (std::size_t k = 0; k < in->size(); ++k) {
      const int a = in->particles(k, ids.data());
      for_each_pair(a, [&](int x, int y) {
        ++up_ptr[std::min(ids[x], ids[y]) + 1];
        ++pairs;
      });
    }
  }
  std::partial_sum(up_ptr.begin(), up_ptr.end(), up_ptr.begin());
  std::vector<std::pair<std::int32_t, long>> up(pairs); // (upper particle, pair number)
  {
    std::vector<long> fill(up_ptr.begin(), up_ptr.end() - 1);
    long number = 0;
    for (const auto& in : interactions) {
      ids.resize(static_cast<std::size_t>(in->max_arity()));
      for (std::size_t k = 0; k < in->size(); ++k) {
        const int a = in->particles(k, ids.data());
        for_each_pair(a, [&](int x, int y) {
          up[fill[std::min(ids[x], ids[y])]++] = {std::max(ids[x], ids[y]), number++};
        });
      }
    }
  }
  // Per particle: the distinct upper neighbours in increasing id (bonds from find_bonds come
  // sorted already), each pair's slot at its neighbour's rows.
  std::vector<long> slot(pairs, 0);
  std::vector<long> degree_rows(n, 0);
  std::vector<std::int32_t> nbr; // distinct upper neighbours, CSR over nbr_ptr
  std::vector<long> nbr_ptr(n + 1, 0);
  nbr.reserve(pairs);
  for (std::size_t p = 0; p < n; ++p) {
    const auto first = up.begin() + up_ptr[p], last = up.begin() + up_ptr[p + 1];
    if (!std::is_sorted(first, last)) std::sort(first, last);
    long off = 0;
    for (auto it = first; it != last; ++it) {
      if (it == first || it->first != (it - 1)->first) {
        if (it != first) off += dofs.count((it - 1)->first);
        nbr.push_back(it->first);
      }
      slot[it->second] = off;
    }
    if (first != last) off += dofs.count((last - 1)->first);
    degree_rows[p] = off;
    nbr_ptr[p + 1] = static_cast<long>(nbr.size());
  }
  {
    std::vector<std::pair<std::int32_t, long>>().swap(up);
    // Split the slots by interaction, pairs in tuple order.
    long at = 0;
    pair_slot_.resize(interactions.size());
    for (std::size_t i = 0; i < interactions.size(); ++i) {
      const auto& in = interactions[i];
      ids.resize(static_cast<std::size_t>(in->max_arity()));
      long count = 0;
      for (std::size_t k = 0; k < in->size(); ++k) {
        const int a = in->particles(k, ids.data());
        count += a * (a - 1) / 2;
      }
      pair_slot_[i].assign(slot.begin() + at, slot.begin() + at + count);
      at += count;
    }
  }
  K_.n = dofs.size();
  K_.node_ptr = dofs.node_ptr();
  K_.node_xy.resize(2 * n);
  for (std::size_t p = 0; p < n; ++p) {
    K_.node_xy[2 * p] = model.particles.x[p];
    K_.node_xy[2 * p + 1] = model.particles.y[p];
  }
  K_.colptr.assign(K_.n + 1, 0);
  for (std::size_t p = 0; p < n; ++p)
    for (int k = 0; k < dofs.count(p); ++k)
      K_.colptr[dofs.first(p) + k + 1] = dofs.count(p) - k + degree_rows[p];
  std::partial_sum(K_.colptr.begin(), K_.colptr.end(), K_.colptr.begin());
  K_.rowind.resize(K_.colptr.back());
  K_.values.assign(K_.colptr.back(), 0.0);
  for (std::size_t p = 0; p < n; ++p)
    for (int k = 0; k < dofs.count(p); ++k) {
      long pos = K_.colptr[dofs.first(p) + k];
      for (int l = k; l < dofs.count(p); ++l)
        K_.rowind[pos++] = dofs.first(p) + l;
      for (long m = nbr_ptr[p]; m < nbr_ptr[p + 1]; ++m)
        for (int l = 0; l < dofs.count(nbr[m]); ++l)
          K_.rowind[pos++] = dofs.first(nbr[m]) + l;
    }
}

// Adds the block Kt(row0.., col0..) (Kt is ld x ld column-major, the layout's components per
// particle) for rows of particle q and columns of particle p. slot < 0 selects p's own diagonal
// block (q == p), lower part only.
void StiffnessAssembler::add_block(int p, int q, long slot, const double* Kt, int ld, int row0,
                                   int col0) {
  const int nc = dofs_.components();
  int k = 0;
  for (int cp = 0; cp < nc; ++cp) {
    if (!dofs_.active(p, cp)) continue;
    const long col = dofs_.first(p) + k;
    long pos;
    int l = 0;
    if (slot < 0) {
      pos = K_.colptr[col];
      for (int cq = 0; cq < nc; ++cq) {
        if (!dofs_.active(q, cq)) continue;
        if (l >= k) K_.values[pos++] += Kt[(col0 + cp) * ld + row0 + cq];
        ++l;
      }
    } else {
      pos = K_.colptr[col] + (dofs_.count(p) - k) + slot;
      for (int cq = 0; cq < nc; ++cq)
        if (dofs_.active(q, cq)) K_.values[pos++] += Kt[(col0 + cp) * ld + row0 + cq];
    }
    ++k;
  }
}

void StiffnessAssembler::assemble() {
  std::fill(K_.values.begin(), K_.values.end(), 0.0);
  const auto interactions = model_interactions(model_);
  const int nc = dofs_.components();
  std::vector<std::int32_t> ids;
  std::vector<double> Kt;
  for (std::size_t i = 0; i < interactions.size(); ++i) {
    const Interaction& in = *interactions[i];
    ids.resize(static_cast<std::size_t>(in.max_arity()));
    Kt.resize(static_cast<std::size_t>(in.max_arity() * nc * in.max_arity() * nc));
    const long* slot = pair_slot_[i].data();
    for (std::size_t k = 0; k < in.size(); ++k) {
      const int a = in.particles(k, ids.data()), ld = a * nc;
      in.tangent(k, Kt.data());
      for (int x = 0; x < a; ++x)
        add_block(ids[x], ids[x], -1, Kt.data(), ld, x * nc, x * nc);
      for_each_pair(a, [&](int x, int y) {
        if (ids[x] > ids[y]) std::swap(x, y); // columns of the lower particle
        add_block(ids[x], ids[y], *slot++, Kt.data(), ld, y * nc, x * nc);
      });
    }
  }
}

std::vector<double> StiffnessAssembler::wall_load() const {
  return bdem::wall_load(model_, dofs_);
}

std::vector<double> wall_load(const Model& model, const DofMap& dofs) {
  // The wall springs' pull at u = 0: minus their internal force there.
  const WallSprings walls(model.walls, model.wall_contacts, model.layout);
  const std::size_t nc = static_cast<std::size_t>(model.layout.components);
  const std::vector<double> zero(nc * model.particles.size(), 0.0);
  std::vector<double> f(zero.size(), 0.0);
  for (std::size_t k = 0; k < walls.size(); ++k)
    walls.add_internal_force(k, zero.data(), f.data());
  for (double& v : f)
    v = -v;
  // Weights: of the owned particles only, so a rank's part adds up to the whole.
  if (model.gravity != 0) {
    const std::size_t y = static_cast<std::size_t>(model.layout.translation(1));
    for (std::size_t p = 0; p < model.owned(); ++p)
      f[nc * p + y] -= model.particles.mass[p] * model.gravity;
  }
  return dofs.restrict_to_unknowns(f);
}

} // namespace bdem
