#include "assembly/assemble_stiffness.hpp"

#include <algorithm>
#include <numeric>

namespace bdem {

// Column c of particle p (its k-th unknown) holds: p's own unknowns k.. (the diagonal block's lower
// part), then, for each bonded neighbour q > p in increasing order, all of q's unknowns. Particle
// ids increase with unknown indices, so the rows of every column come out sorted.
StiffnessAssembler::StiffnessAssembler(const Model& model, const DofMap& dofs)
    : model_(model), dofs_(dofs) {
  const std::size_t n = model.particles.size();
  const Bonds& B = model.bonds;
  // Upper neighbours of each particle, CSR, in bond order (bonds are sorted by (i, j)).
  std::vector<long> up_ptr(n + 1, 0);
  for (std::size_t b = 0; b < B.size(); ++b)
    ++up_ptr[std::min(B.i[b], B.j[b]) + 1];
  std::partial_sum(up_ptr.begin(), up_ptr.end(), up_ptr.begin());
  std::vector<long> bond_at(B.size());
  {
    std::vector<long> fill(up_ptr.begin(), up_ptr.end() - 1);
    for (std::size_t b = 0; b < B.size(); ++b)
      bond_at[fill[std::min(B.i[b], B.j[b])]++] = b;
  }
  bond_slot_.assign(B.size(), 0);
  degree_rows_.assign(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    // Sort this particle's upper neighbours by id (already sorted for find_bonds output).
    auto first = bond_at.begin() + up_ptr[p], last = bond_at.begin() + up_ptr[p + 1];
    std::sort(first, last,
              [&](long a, long b) { return std::max(B.i[a], B.j[a]) < std::max(B.i[b], B.j[b]); });
    long off = 0;
    for (auto it = first; it != last; ++it) {
      bond_slot_[*it] = off;
      off += dofs.count(std::max(B.i[*it], B.j[*it]));
    }
    degree_rows_[p] = off;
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
      K_.colptr[dofs.first(p) + k + 1] = dofs.count(p) - k + degree_rows_[p];
  std::partial_sum(K_.colptr.begin(), K_.colptr.end(), K_.colptr.begin());
  K_.rowind.resize(K_.colptr.back());
  K_.values.assign(K_.colptr.back(), 0.0);
  for (std::size_t p = 0; p < n; ++p)
    for (int k = 0; k < dofs.count(p); ++k) {
      long pos = K_.colptr[dofs.first(p) + k];
      for (int l = k; l < dofs.count(p); ++l)
        K_.rowind[pos++] = dofs.first(p) + l;
      for (long m = up_ptr[p]; m < up_ptr[p + 1]; ++m) {
        const long b = bond_at[m];
        const int q = std::max(B.i[b], B.j[b]);
        for (int l = 0; l < dofs.count(q); ++l)
          K_.rowind[pos++] = dofs.first(q) + l;
      }
    }
}

// Adds the 3x3 block Kb(row0.., col0..) (Kb is 6x6 column-major) for rows of particle q and
// columns of particle p. slot < 0 selects p's own diagonal block (q == p), lower part only.
void StiffnessAssembler::add_block(int p, int q, long slot, const double* Kb, int row0, int col0) {
  int k = 0;
  for (int cp = 0; cp < 3; ++cp) {
    if (!dofs_.active(p, cp)) continue;
    const long col = dofs_.first(p) + k;
    long pos;
    int l = 0;
    if (slot < 0) {
      pos = K_.colptr[col];
      for (int cq = 0; cq < 3; ++cq) {
        if (!dofs_.active(q, cq)) continue;
        if (l >= k) K_.values[pos++] += Kb[(col0 + cp) * 6 + row0 + cq];
        ++l;
      }
    } else {
      pos = K_.colptr[col] + (dofs_.count(p) - k) + slot;
      for (int cq = 0; cq < 3; ++cq)
        if (dofs_.active(q, cq)) K_.values[pos++] += Kb[(col0 + cp) * 6 + row0 + cq];
    }
    ++k;
  }
}

void StiffnessAssembler::assemble() {
  std::fill(K_.values.begin(), K_.values.end(), 0.0);
  const BondLaw law(model_.law);
  const Bonds& B = model_.bonds;
  for (std::size_t b = 0; b < B.size(); ++b) {
    const Matrix6 Kb = law.stiffness(model_.frame(b));
    int i = B.i[b], j = B.j[b];
    int oi = 0, oj = 3; // offsets of i's and j's DOFs inside Kb
    if (i > j) {
      std::swap(i, j);
      std::swap(oi, oj);
    }
    add_block(i, i, -1, Kb.data(), oi, oi);
    add_block(j, j, -1, Kb.data(), oj, oj);
    add_block(i, j, bond_slot_[b], Kb.data(), oj, oi);
  }
  for (const auto& c : model_.wall_contacts) {
    const Wall& w = model_.walls[c.wall];
    double Kw[36];
    wall_spring_stiffness(w, Kw);
    add_block(c.particle, c.particle, -1, Kw, 0, 0);
  }
}

std::vector<double> StiffnessAssembler::wall_load() const {
  return bdem::wall_load(model_, dofs_);
}

std::vector<double> wall_load(const Model& model, const DofMap& dofs) {
  std::vector<double> u3(3 * model.particles.size(), 0.0);
  for (const auto& c : model.wall_contacts) {
    const Wall& w = model.walls[c.wall];
    const double un = w.nx * w.ux + w.ny * w.uy;
    u3[3 * c.particle] += w.kn * un * w.nx;
    u3[3 * c.particle + 1] += w.kn * un * w.ny;
  }
  // Weights: of the owned particles only, so a rank's part adds up to the whole.
  if (model.gravity != 0)
    for (std::size_t p = 0; p < model.owned(); ++p)
      u3[3 * p + 1] -= model.particles.mass[p] * model.gravity;
  return dofs.restrict_to_unknowns(u3);
}

} // namespace bdem
