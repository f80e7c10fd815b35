#include "drivers/build_model.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "drivers/loading/LoadingTest.hpp"
#include "drivers/packings/PackingStyle.hpp"
#include "interactions/law_registry.hpp"
#include "io/BondPairsFile.hpp"
#include "model/BondPairs.hpp"
#include "solvers/solver_choice.hpp"

namespace bdem {

namespace {
// Memory: bytes per particle and per bond of a run, without CHOLMOD's factor, measured with
// /usr/bin/time on triangle packings of 1e4 and 9e4 disks (static 3.6 KB and explicit 1.1 KB per
// disk, about 3 bonds each), rounded up; the factor's entries (CHOLMOD's supernodal L, with its
// indices) about 16 bytes each.
constexpr double kBytesPerParticle = 1000, kBytesPerBond = 300, kBytesPerFactorEntry = 16;

std::string gigabytes(double bytes) {
  std::ostringstream s;
  s.precision(3);
  s << bytes / 1e9 << " GB";
  return s.str();
}

// At least this many bonds per disk: the six neighbours of a close packing, shared.
constexpr double kMinBondsPerParticle = 3;

void refuse_beyond_memory(const std::string& what, const MemoryEstimate& e) {
  const double have = machine_memory_bytes();
  if (!(have > 0) || e.bytes <= have) return;
  std::ostringstream s;
  s.precision(3);
  s << what << ": the model does not fit in memory: about " << e.particles << " particles and "
    << e.bonds << " bonds";
  if (e.factor_entries > 0) s << ", a CHOLMOD factor of about " << e.factor_entries << " entries";
  s << " need about " << gigabytes(e.bytes) << ", and this machine has " << gigabytes(have)
    << " available";
  throw CaseError(s.str());
}

void check_packing_fits(const PackingConfig& p, int rows) {
  const PackingStyle& style = find_packing(p.type);
  const double n = style.particle_estimate(p, rows);
  if (n <= 0) return; // counted once built
  MemoryEstimate e;
  e.particles = n;
  e.bonds = kMinBondsPerParticle * n;
  e.bytes = kBytesPerParticle * n + kBytesPerBond * e.bonds;
  refuse_beyond_memory(style.size_keys(), e);
}
} // namespace

double machine_memory_bytes() {
  double bytes = 0;
  // What the kernel would give now without swapping.
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    double kb = 0;
    meminfo >> kb;
    if (key == "MemAvailable:") {
      bytes = kb * 1024;
      break;
    }
    meminfo.ignore(256, '\n');
  }
  if (!(bytes > 0)) {
    const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && size > 0) bytes = static_cast<double>(pages) * static_cast<double>(size);
  }
  // A container's limit (cgroup v2) binds before the machine's.
  std::ifstream limit("/sys/fs/cgroup/memory.max");
  double cap = 0;
  if (limit >> cap && cap > 0 && (!(bytes > 0) || cap < bytes)) bytes = cap;
  return bytes;
}

MemoryEstimate estimate_memory(const CaseConfig& c, double particles, double bond_gap) {
  MemoryEstimate e;
  e.particles = particles;
  // Bonds: from the contact number asked for, or the disks whose centres lie within 2 r + gap of
  // one (a packing of solid fraction ~0.9), never fewer than a close packing's.
  // (r: a quarter of the mean diameter; 0 when the packing's diameters are known once built.)
  const double r = 0.25 * find_packing(c.packing.type).mean_diameter(c.packing);
  double per = kMinBondsPerParticle;
  if (c.bonds.target_cn)
    per = std::max(per, *c.bonds.target_cn / 2);
  else if (r > 0)
    per = std::max(per, 0.45 * std::pow((2 * r + bond_gap) / r, 2));
  per = std::min(per, std::max(0.0, (particles - 1) / 2)); // at most every pair
  e.bonds = per * particles;
  // The static tests (those `bdem static` runs) and explicit runs that start from the static
  // equilibrium factor K with CHOLMOD: nested dissection of a planar graph leaves about
  // 3.3 dofs log2(dofs) entries in L (measured: 1.3e6 at 3e4 dofs, 1.6e7 at 2.7e5).
  // solver.type = "auto" factors where the size alone picks CHOLMOD; beyond that it weighs the
  // factor's predicted memory itself (drivers/solver_pick) and takes PETSc when it would not fit.
  const double dofs = bond_law_style(c.bonds.law).layout.components * particles;
  const int dim = bond_law_style(c.bonds.law).layout.dim;
  // The explicit start and cases the PETSc path cannot take factor under auto at any size.
  const bool auto_factors = direct_by_size(dofs, dim) || c.bonds.floppy == "zero" ||
                            (c.bonds.law == "dlsm" && c.bonds.dlsm_shear == "pair");
  const bool start = c.explicit_.start == "static";
  const bool factors =
      (c.solver.type == "cholmod" || (c.solver.type == "auto" && (start || auto_factors))) &&
      (find_loading_test(c.test.type).runs(Command::static_solve) || start);
  if (factors) {
    e.factor_entries = std::min(3.3 * dofs * std::log2(std::max(2.0, dofs)) * (per / 3),
                                dofs * (dofs + 1) / 2); // at most a dense triangle
  }
  e.bytes = kBytesPerParticle * particles + kBytesPerBond * e.bonds +
            kBytesPerFactorEntry * e.factor_entries;
  return e;
}

Particles build_packing(const PackingConfig& p, int rows) {
  check_packing_fits(p, rows);
  return find_packing(p.type).build(p, rows);
}

PackingPiece build_piece(const PackingConfig& p, int rows, Exchange& ex) {
  check_packing_fits(p, rows); // the ranks share a machine's memory
  return find_packing(p.type).build_piece(p, rows, ex);
}

BondLawParams bond_law_params(const BondsConfig& b) {
  BondLawParams law;
  law.name = b.law;
  law.kn = b.kn;
  law.ks = b.ks_ratio * b.kn;
  law.dwr = b.dwr;
  law.lever = b.shear_lever == "radius" ? ShearLever::Radius : ShearLever::MidGap;
  law.dlsm_shear = b.dlsm_shear == "pair" ? DlsmShear::Pair : DlsmShear::Energy;
  if (law.dlsm_shear != DlsmShear::Energy && b.law != "dlsm")
    throw CaseError("bonds.dlsm_shear = \"" + b.dlsm_shear +
                    "\" is a key of bonds.law = \"dlsm\" only (bonds.law is \"" + b.law + "\")");
  if (b.tensile_strength) law.tensile_strength = *b.tensile_strength;
  if (b.cohesion) law.cohesion = *b.cohesion;
  law.friction_angle = b.friction_angle * std::numbers::pi / 180;
  try { // the law's own checks: keys it cannot take
    bond_law_style(law.name).check(law);
  } catch (const std::invalid_argument& e) {
    throw CaseError(e.what());
  }
  return law;
}

void set_bond_law(const BondsConfig& b, Model& m) {
  m.law = bond_law_params(b);
  m.layout = bond_law_style(m.law.name).layout;
}

int case_dimension(const CaseConfig& c) {
  const int packing = find_packing(c.packing.type).dim();
  const int law = bond_law_style(c.bonds.law).layout.dim;
  // A packing file holds disks or spheres: the law says which it must be (form_bonds checks).
  if (packing == 0) return law;
  if (packing != law)
    throw CaseError(c.file + ": bonds.law = \"" + c.bonds.law + "\" is a law of " +
                    std::to_string(law) + "D particles, and packing.type = \"" + c.packing.type +
                    "\" makes " + (packing == 3 ? "3D spheres" : "2D disks") +
                    (law == 3 ? " (the 3D law runs on packing.type = \"cubic\")"
                              : " (a 3D packing takes bonds.law = \"dlsm\")"));
  return packing;
}

void refuse_3d(const CaseConfig& c, const std::string& what) {
  const int packing = find_packing(c.packing.type).dim();
  if (packing == 2 || (packing == 0 && bond_law_style(c.bonds.law).layout.dim != 3)) return;
  throw CaseError(c.file + ": packing.type = \"" + c.packing.type + "\" is a 3D model, and " +
                  what +
                  " does not run on one yet (a 3D case runs with bdem static, explicit, resume, "
                  "crosscheck, calibrate and analyze with test.type = \"ucs\", and with bdem "
                  "static and compare with test.type = \"punch\" in plane strain)");
}

void form_bonds(const CaseConfig& c, Model& m) {
  if (const int dim = case_dimension(c); m.particles.is_3d() != (dim == 3))
    throw CaseError(c.file + ": packing.file = \"" + c.packing.file + "\" holds " +
                    (m.particles.is_3d() ? "spheres (x, y, z, r rows)" : "disks (x, y, r rows)") +
                    ", and bonds.law = \"" + c.bonds.law + "\" is a law of " + std::to_string(dim) +
                    "D particles" + (dim == 3 ? " (its file has x, y, z, r rows)" : ""));
  if (auto own = find_packing(c.packing.type).own_bonds(c.packing)) {
    // A lattice's own bonds: no gap, no rattlers (every sphere has its neighbours).
    m.bond_gap = 0;
    refuse_beyond_memory(c.file, estimate_memory(c, static_cast<double>(m.particles.size()), 0));
    m.bonds = std::move(*own);
    return;
  }
  if (!c.bonds.pairs.empty()) {
    // The user's network: no gap (as a lattice's own bonds), rattlers as for Eq. 12's.
    m.bond_gap = 0;
    refuse_beyond_memory(c.file, estimate_memory(c, static_cast<double>(m.particles.size()), 0));
    try {
      m.bonds = bonds_of_pairs(m.particles, read_bond_pairs(c.bonds.pairs, m.particles.size()));
    } catch (const std::invalid_argument& e) { // the packing file refuses shared centres first
      throw CaseError(c.file + ": bonds.pairs = \"" + c.bonds.pairs + "\": " + e.what());
    }
    connect(c, m);
    return;
  }
  m.bond_gap = c.dgap();
  if (c.bonds.target_cn && m.particles.is_3d())
    throw CaseError(c.file + ": bonds.target_cn finds dGap among disks; a 3D packing file's "
                             "bonds take bonds.gap (on a cubic lattice of spacing d, between "
                             "(sqrt 2 - 1) d and (sqrt 3 - 1) d for the DLSM's 18 neighbours)");
  if (c.bonds.target_cn) {
    try {
      m.bond_gap = gap_for_contact_number(m.particles, *c.bonds.target_cn).gap;
    } catch (const std::invalid_argument& e) {
      throw CaseError(c.file + ": " + e.what());
    }
  }
  connect(c, m);
}

namespace {
// Keeps the particles not listed in `drop` (ascending).
template <class Id>
Particles without(const Particles& p, const std::vector<Id>& drop) {
  Particles kept;
  std::size_t next = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (next < drop.size() && static_cast<std::size_t>(drop[next]) == k) {
      ++next;
      continue;
    }
    kept.copy_from(p, k);
  }
  return kept;
}
} // namespace

void remove_particles(const CaseConfig& c, Model& m, const std::vector<long>& ids) {
  // Given pairs: those among the particles left, renumbered (connect keeps m.bonds).
  std::vector<BondPair> left;
  if (!c.bonds.pairs.empty()) left = pairs_without(pairs_of(m.bonds), m.particles.size(), ids);
  m.particles = without(m.particles, ids);
  if (m.particles.size() < 2) throw CaseError(c.file + ": fewer than 2 particles are left");
  if (!c.bonds.pairs.empty()) m.bonds = bonds_of_pairs(m.particles, left);
  connect(c, m);
}

void connect(const CaseConfig& c, Model& m) {
  const bool given = !c.bonds.pairs.empty(); // m.bonds are the given pairs' bonds
  refuse_beyond_memory(c.file,
                       estimate_memory(c, static_cast<double>(m.particles.size()), m.bond_gap));
  if (!given) m.bonds = find_bonds(m.particles, m.bond_gap);
  // Rattlers: a disk on fewer than two bonds cannot be held (it swings about its one bond, or
  // floats). Removing one can leave a neighbour with too few, hence the repetition.
  for (;;) {
    const std::vector<int> deg = bond_degree(m.particles.size(), m.bonds);
    std::vector<int> loose;
    for (std::size_t k = 0; k < deg.size(); ++k)
      if (deg[k] < 2) loose.push_back(static_cast<int>(k));
    if (loose.empty()) break;
    if (c.bonds.rattlers == "error") {
      std::string ids;
      for (std::size_t k = 0; k < std::min<std::size_t>(10, loose.size()); ++k)
        ids += (k ? ", " : "") + std::to_string(loose[k]);
      throw CaseError(c.file + ": bonds.rattlers = \"error\": " + std::to_string(loose.size()) +
                      " particles have fewer than 2 bonds (first ids: " + ids + ")");
    }
    Particles kept = without(m.particles, loose);
    if (kept.size() < 2)
      throw CaseError(c.file + (given ? ": no particle keeps two of the bonds.pairs"
                                      : ": no particle keeps two bonds at this dGap (bonds.gap "
                                        "or bonds.target_cn)"));
    m.rattlers_removed += loose.size();
    std::vector<BondPair> left;
    if (given)
      left = pairs_without(pairs_of(m.bonds), m.particles.size(),
                           std::vector<long>(loose.begin(), loose.end()));
    m.particles = std::move(kept);
    m.bonds = given ? bonds_of_pairs(m.particles, left) : find_bonds(m.particles, m.bond_gap);
  }
}

void check_explicit_scales(const CaseConfig& c, const Model& m) {
  if (!c.contacts_on() || !c.contacts.skin || m.particles.size() == 0) return;
  double mean_d = 0;
  for (double r : m.particles.radius)
    mean_d += 2 * r / static_cast<double>(m.particles.size());
  // The Verlet list holds every pair within the skin: at 5 mean diameters about 100 pairs per
  // disk, beyond that the list and every step grow with the skin squared, and a skin the size of
  // the specimen lists all pairs (a run of hours).
  const double bound = kMaxSkinDiameters * mean_d;
  if (*c.contacts.skin <= bound) return;
  std::ostringstream s;
  s << c.file << ": contacts.skin = " << *c.contacts.skin << " m: must be at most "
    << kMaxSkinDiameters << " mean disk diameters (" << bound << " m)";
  throw CaseError(s.str());
}

Model build_model(const CaseConfig& c) {
  Model m;
  m.particles = build_packing(c.packing, c.rows());
  form_bonds(c, m);
  set_bond_law(c.bonds, m);
  m.gravity = c.loads.gravity;
  return m;
}

} // namespace bdem
