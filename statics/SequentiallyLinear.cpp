#include "statics/SequentiallyLinear.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "assembly/assemble_stiffness.hpp"
#include "interactions/bonded_disk.hpp"
#include "interactions/wall_spring.hpp"

namespace bdem {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

BondForce bond_force(const BondedDiskLaw& law, const Model& m, std::size_t b,
                     const std::vector<double>& u) {
  const BondFrame f = law.frame(m, b);
  const std::size_t i = static_cast<std::size_t>(m.bonds.i[b]);
  const std::size_t j = static_cast<std::size_t>(m.bonds.j[b]);
  return law.force(f, BondedDiskLaw::strain(f, &u[3 * i], &u[3 * j]));
}

double bond_width(const Model& m, std::size_t b) {
  return 2 * std::min(m.particles.radius[m.bonds.i[b]], m.particles.radius[m.bonds.j[b]]);
}

struct Components {
  std::vector<int> parent;
  explicit Components(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int a) {
    while (parent[a] != a)
      a = parent[a] = parent[parent[a]];
    return a;
  }
  void join(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

} // namespace

SequentiallyLinear::SequentiallyLinear(const Model& m, const DofMap& dofs, std::vector<int> anchors,
                                       SequentiallyLinearOptions o)
    : model_(m), dofs_(dofs), anchors_(std::move(anchors)), options_(std::move(o)),
      solver_(options_.ordering) {
  if (m.layout.dim != 2 || m.layout.components != 3 || m.law.name != "bonded_disk")
    throw std::invalid_argument("the quasi-static method takes 2D bonded-disk models only");
  if (m.gravity != 0)
    throw std::invalid_argument("the quasi-static method takes no gravity (loads.gravity): the "
                                "response would not be proportional to the platens' travel");
  if (anchors_.empty()) throw std::invalid_argument("the quasi-static method needs a pinned disk");
  const std::size_t n = m.particles.size();
  broken_.assign(m.bonds.size(), BondBreak::none);
  grounded_.assign(n, 0);
  released_.assign(m.wall_contacts.size(), 0);
  f_ = wall_load(m, dofs);
  StiffnessAssembler a(m, dofs);
  a.assemble();
  diagonal_ = a.matrix().diagonal();
  refactor();
}

Model SequentiallyLinear::damaged_model(const Model& m, const std::vector<BondBreak>& broken,
                                        const std::vector<std::uint8_t>& released) {
  Model d = m;
  d.wall_contacts.clear();
  for (std::size_t k = 0; k < m.wall_contacts.size(); ++k)
    if (!released[k]) d.wall_contacts.push_back(m.wall_contacts[k]);
  Bonds& b = d.bonds;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < m.bonds.size(); ++k) {
    if (broken[k] != BondBreak::none) continue;
    b.i[kept] = b.i[k], b.j[kept] = b.j[k], b.nx[kept] = b.nx[k], b.ny[kept] = b.ny[k];
    b.length[kept] = b.length[k], b.gap[kept] = b.gap[k];
    ++kept;
  }
  b.i.resize(kept), b.j.resize(kept), b.nx.resize(kept), b.ny.resize(kept);
  b.length.resize(kept), b.gap.resize(kept);
  return d;
}

SymmetricMatrix SequentiallyLinear::damaged_stiffness(const Model& m, const DofMap& dofs,
                                                      const std::vector<BondBreak>& broken,
                                                      const std::vector<std::uint8_t>& grounded,
                                                      const std::vector<std::uint8_t>& released,
                                                      const std::vector<double>& diagonal) {
  const Model d = damaged_model(m, broken, released);
  StiffnessAssembler a(d, dofs);
  a.assemble();
  SymmetricMatrix K = a.matrix();
  // The diagonal is the first entry of each column (assembly/assemble_stiffness.cpp).
  for (std::size_t p = 0; p < grounded.size(); ++p)
    if (grounded[p])
      for (long k = dofs.first(p); k < dofs.first(p + 1); ++k)
        K.values[K.colptr[k]] += diagonal[k];
  return K;
}

void SequentiallyLinear::refactor() {
  const SymmetricMatrix K =
      damaged_stiffness(model_, dofs_, broken_, grounded_, released_, diagonal_);
  solver_.analyse(K);
  solver_.factor(K); // throws SingularSystem for a mechanism
  if (solver_.suspect_singular())
    throw SingularSystem("the damaged network's stiffness matrix is singular", -1);
  ++refactors_;
  // A fresh factor's solve is checked against the matrix it came from (the downdated ones are
  // equal to a fresh factorisation to round-off: tests/test_quasi_static.cpp).
  const std::vector<double> x = solve();
  const std::vector<double> Kx = K.multiply(x);
  double r = 0, n = 0;
  for (std::size_t i = 0; i < Kx.size(); ++i)
    r += (Kx[i] - f_[i]) * (Kx[i] - f_[i]), n += f_[i] * f_[i];
  if (!(std::sqrt(r) <= 1e-8 * std::sqrt(n)))
    throw SingularSystem("the damaged network's solve misses its load (relative residual " +
                             std::to_string(n > 0 ? std::sqrt(r / n) : r) + ")",
                         -1);
}

std::vector<double> SequentiallyLinear::solve() {
  const auto t0 = Clock::now();
  const std::vector<double> x = solver_.solve(f_);
  for (double v : x) // every event's answer finite, or the run stops here
    if (!std::isfinite(v))
      throw SingularSystem("the damaged network's solve gave a non-finite displacement", -1);
  u_ = dofs_.expand(x);
  solve_seconds_ += since(t0);
  return x;
}

std::vector<double> SequentiallyLinear::active_load() const {
  Model loads = model_;
  loads.wall_contacts = active_contacts();
  return wall_load(loads, dofs_);
}

std::vector<WallContact> SequentiallyLinear::active_contacts() const {
  std::vector<WallContact> a;
  for (std::size_t k = 0; k < released_.size(); ++k)
    if (!released_[k]) a.push_back(model_.wall_contacts[k]);
  return a;
}

std::vector<WallReaction> SequentiallyLinear::unit_reactions() const {
  return wall_reactions(model_.walls, active_contacts(), u_, model_.layout);
}

std::vector<BondForce> SequentiallyLinear::unit_bond_forces() const {
  const BondedDiskLaw law(model_.law);
  std::vector<BondForce> F(model_.bonds.size(), BondForce{0, 0, 0});
  for (std::size_t b = 0; b < F.size(); ++b)
    if (broken_[b] == BondBreak::none) F[b] = bond_force(law, model_, b, u_);
  return F;
}

BondEvent SequentiallyLinear::next_event() const {
  const BondedDiskLaw law(model_.law);
  const std::size_t nb = model_.bonds.size();
  std::vector<BondedDiskLaw::Critical> at(nb);
  double least = INFINITY;
  for (std::size_t b = 0; b < nb; ++b) {
    if (broken_[b] != BondBreak::none) continue;
    // A grounded fragment carries nothing: its displacements are round-off.
    if (grounded_[model_.bonds.i[b]] && grounded_[model_.bonds.j[b]]) continue;
    at[b] = law.critical_load_factor(law.frame(model_, b), bond_force(law, model_, b, u_),
                                     bond_width(model_, b));
    least = std::min(least, at[b].lambda);
  }
  BondEvent e;
  if (!(least < INFINITY)) return e;
  const double reach = least * (1 + options_.tie_tolerance);
  for (std::size_t b = 0; b < nb; ++b)
    if (at[b].kind != BondBreak::none && at[b].lambda <= reach) {
      e.bonds.push_back(b);
      e.kinds.push_back(at[b].kind);
    }
  e.lambda = least;
  return e;
}

std::vector<int> SequentiallyLinear::detached_by(const std::vector<std::size_t>& bonds,
                                                 std::string& mechanism) const {
  const std::size_t n = model_.particles.size();
  std::vector<std::uint8_t> cut(model_.bonds.size(), 0);
  for (std::size_t b : bonds)
    cut[b] = 1;
  Components comp(n);
  for (std::size_t b = 0; b < model_.bonds.size(); ++b)
    if (broken_[b] == BondBreak::none && !cut[b]) comp.join(model_.bonds.i[b], model_.bonds.j[b]);
  std::vector<std::uint8_t> anchored(n, 0);
  std::vector<std::uint32_t> walls(n, 0); // bit w: touches wall w (the first 32)
  for (int a : anchors_)
    anchored[comp.find(a)] = 1;
  std::vector<long> size(n, 0);
  for (std::size_t p = 0; p < n; ++p)
    ++size[comp.find(static_cast<int>(p))];
  for (std::size_t k = 0; k < released_.size(); ++k)
    if (!released_[k]) {
      const WallContact& c = model_.wall_contacts[k];
      walls[comp.find(c.particle)] |= 1u << (c.wall % 32);
    }
  std::vector<int> detached;
  for (std::size_t p = 0; p < n; ++p) {
    const int r = comp.find(static_cast<int>(p));
    if (anchored[r] || grounded_[p]) continue;
    if (walls[r] & (walls[r] - 1)) { // two walls or more
      mechanism = "a fragment of " + std::to_string(size[r]) + " disk(s) (disk " +
                  std::to_string(r) +
                  " among them) is held between the frictionless platens, "
                  "no longer bonded to the pinned disk: a mechanism";
      return {};
    }
    detached.push_back(static_cast<int>(p));
  }
  return detached;
}

void SequentiallyLinear::add_bond_columns(std::size_t b, LowRankColumns& C) const {
  const BondedDiskLaw law(model_.law);
  const BondFrame f = law.frame(model_, b);
  const Eigen::Matrix<double, 3, 6> B = BondedDiskLaw::kinematics(f);
  const double k[3] = {model_.law.kn, model_.law.ks, law.bending_stiffness(f)};
  const std::size_t ends[2] = {static_cast<std::size_t>(model_.bonds.i[b]),
                               static_cast<std::size_t>(model_.bonds.j[b])};
  std::vector<long> rows;
  std::vector<double> vals;
  for (int r = 0; r < 3; ++r) {
    if (!(k[r] > 0)) continue;
    rows.clear(), vals.clear();
    const double s = std::sqrt(k[r]);
    for (int e = 0; e < 2; ++e)
      for (int c = 0; c < 3; ++c) {
        const long at = dofs_.index(ends[e], c);
        const double v = s * B(r, 3 * e + c);
        if (at >= 0 && v != 0) rows.push_back(at), vals.push_back(v);
      }
    if (!rows.empty()) C.add(rows, vals);
  }
}

std::string SequentiallyLinear::apply(const BondEvent& e) {
  std::string mechanism;
  const std::vector<int> detached = detached_by(e.bonds, mechanism);
  if (!mechanism.empty()) return mechanism;
  const auto t0 = Clock::now();
  LowRankColumns ground, cut;
  for (int p : detached)
    for (long k = dofs_.first(p); k < dofs_.first(p + 1); ++k)
      ground.add({k}, {std::sqrt(diagonal_[k])});
  for (std::size_t b : e.bonds)
    add_bond_columns(b, cut);
  const std::vector<BondBreak> before = broken_;
  const std::vector<std::uint8_t> grounded_before = grounded_, released_before = released_;
  for (std::size_t k = 0; k < e.bonds.size(); ++k)
    broken_[e.bonds[k]] = e.kinds[k];
  for (int p : detached)
    grounded_[p] = 1;
  // A loose fragment's wall springs go: the platen no longer pushes it (it carried nothing).
  bool load_changed = false;
  for (std::size_t k = 0; k < released_.size(); ++k) {
    const WallContact& c = model_.wall_contacts[k];
    if (released_[k] || !grounded_[c.particle]) continue;
    released_[k] = 1, load_changed = true;
    const Wall& w = model_.walls[c.wall];
    std::vector<long> rows;
    std::vector<double> vals;
    const double s = std::sqrt(w.kn), n[2] = {w.nx, w.ny};
    for (int d = 0; d < 2; ++d) {
      const long at = dofs_.index(c.particle, d);
      if (at >= 0 && n[d] != 0) rows.push_back(at), vals.push_back(s * n[d]);
    }
    if (!rows.empty()) cut.add(rows, vals);
  }
  if (load_changed) f_ = active_load();
  bool ok = true;
  if (options_.refactor_always || ground.columns() + cut.columns() > options_.refactor_rank) {
    try {
      refactor();
    } catch (const SingularSystem&) {
      ok = false;
    }
  } else {
    // The ground springs go in first, so the matrix stays definite through the downdate.
    ok = solver_.modify(true, ground) && solver_.modify(false, cut);
    if (ok) {
      ++updates_;
      solve();
    }
  }
  change_seconds_ += since(t0);
  if (!ok) {
    broken_ = before;
    grounded_ = grounded_before;
    released_ = released_before;
    f_ = active_load();
    refactor(); // back to the state before the event (the factor was spoilt)
    return "breaking bond " + std::to_string(e.bonds.front()) +
           " leaves the stiffness matrix singular: a mechanism";
  }
  broken_count_ += e.bonds.size();
  return {};
}

} // namespace bdem
