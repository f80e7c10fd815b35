// Quasi-static fracture event by event (statics/SequentiallyLinear, drivers/run_quasi_static):
// the factor changed by low-rank downdates solves the damaged network as a fresh factorisation
// does, the first event's load is the closed-form strength of a bonded pair and the load at which
// the static solver's bond forces meet the explicit criterion, the intact modulus is the static
// UCS's E, reruns repeat the events, and what the method cannot run is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <omp.h>
#include <string>
#include <unistd.h>

#include "assembly/assemble_stiffness.hpp"
#include "drivers/run_case.hpp"
#include "drivers/run_quasi_static.hpp"
#include "interactions/bonded_disk.hpp"
#include "io/CaseFile.hpp"
#include "statics/SequentiallyLinear.hpp"
#include "statics/StaticSolve.hpp"
#include "tests/builders.hpp"

using namespace bdem;

namespace {

// cases/ucs_failure.toml's material on an 80 m x 160 m specimen (about 360 disks).
std::string material(const std::string& test, const std::string& test_keys = "") {
  return test::rock_case(80, 160) +
         "ks_ratio = 0.2\ndwr = 0.5\ntensile_strength = 2e6\ncohesion = 4e6\n"
         "friction_angle = 30.0\n[test]\ntype = \"" +
         test + "\"\nmethod = \"quasi_static\"\n" + test_keys;
}

double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0, n = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    d += (a[k] - b[k]) * (a[k] - b[k]), n += b[k] * b[k];
  return std::sqrt(d / n);
}

// The model without its broken bonds.
Model without(const Model& m, const std::vector<BondBreak>& broken) {
  Model d = m;
  d.bonds = Bonds{};
  for (std::size_t b = 0; b < m.bonds.size(); ++b) {
    if (broken[b] != BondBreak::none) continue;
    d.bonds.i.push_back(m.bonds.i[b]), d.bonds.j.push_back(m.bonds.j[b]);
    d.bonds.nx.push_back(m.bonds.nx[b]), d.bonds.ny.push_back(m.bonds.ny[b]);
    d.bonds.length.push_back(m.bonds.length[b]), d.bonds.gap.push_back(m.bonds.gap[b]);
  }
  return d;
}

// Disk 0 held, disk 1 (2 m to its right) pulled or pushed by a wall spring of stiffness kw
// displaced by 1 m; the bond is the law's (dwr 0.5, ks = 0.5 kn), touching.
struct Pair {
  Model m;
  DofMap dofs{2, true};
};
void make_pair(Pair& p, double nx, double ny, double kw, double tensile, double cohesion,
               double phi) {
  p.m = test::disk_pair(true, 0.5, 0.5);
  p.m.law.tensile_strength = tensile;
  p.m.law.cohesion = cohesion;
  p.m.law.friction_angle = phi;
  // The wall touches disk 1 where its normal n (pointing into the disk) enters it, and is
  // displaced by n: it pushes.
  const double cx = 2 - nx, cy = -ny; // the point of disk 1's surface the wall touches
  p.m.walls = {Wall{"w", nx, ny, nx * cx + ny * cy, kw, nx, ny}};
  p.m.wall_contacts = {WallContact{0, 1}};
  p.dofs = test::pinned_dofs(p.m, true, {{0, 0}, {0, 1}, {0, 2}});
}

} // namespace

// The closed forms of docs/breakage.md, in proportional loading: in tension F_n = sigma_t w; in
// shear |F_s| = c w + N tan(phi) (no moment); in bending M = sigma_t (w/2) d_b.
TEST(QuasiStatic, CriticalLoadFactorIsTheCriterionsClosedForm) {
  BondLawParams p = test::lattice_law(0.5, 0.5);
  p.tensile_strength = 2e6, p.cohesion = 4e6, p.friction_angle = 30 * std::numbers::pi / 180;
  const BondedDiskLaw law(p);
  const BondFrame f = law.frame(1, 0, 1, 1, 0);
  const double w = 2, tan_phi = std::tan(p.friction_angle);
  auto at = [&](BondForce F) { return law.critical_load_factor(f, F, w); };
  EXPECT_NEAR(at({1, 0, 0}).lambda, 2e6 * w, 1e-6);
  EXPECT_EQ(at({1, 0, 0}).kind, BondBreak::tension);
  const double N = 0.7; // compression, per unit load
  const auto s = at({-N, 1, 0});
  EXPECT_NEAR(s.lambda, 4e6 * w + s.lambda * N * tan_phi, 1e-6);
  EXPECT_EQ(s.kind, BondBreak::shear);
  EXPECT_NEAR(at({0, 0, 1}).lambda, 2e6 * (w / 2) * f.db, 1e-6);
  EXPECT_EQ(at({-1, 0, 0}).kind, BondBreak::none) << "pure compression never breaks";
  EXPECT_EQ(at({-1, 0, 0}).lambda, INFINITY);
  // Against breaks(), the explicit solver's check, on arbitrary forces: just below lambda the
  // bond holds, just above it breaks, as the closed form says.
  for (const BondForce F : {BondForce{0.3, -0.8, 0.5}, BondForce{-2, 0.1, -0.9}, BondForce{1, 1, 1},
                            BondForce{-0.2, 3, 0}}) {
    const auto c = at(F);
    ASSERT_LT(c.lambda, INFINITY);
    auto times = [&](double s) { return BondForce{F.normal * s, F.shear * s, F.moment * s}; };
    EXPECT_EQ(law.breaks(f, times(c.lambda * (1 - 1e-9)), w), BondBreak::none);
    EXPECT_EQ(law.breaks(f, times(c.lambda * (1 + 1e-9)), w), c.kind);
  }
}

// A bonded pair pulled through a wall spring in series with the bond: the first event is at the
// travel that stretches the bond to F_n = sigma_t w, (1/kw + 1/kn) sigma_t w; pushed sideways, at
// the closed form of the pair under a shear force with the moment it brings.
TEST(QuasiStatic, FirstEventOfABondedPairIsItsClosedFormStrength) {
  const double kw = 3e9, kn = 1e9, sigma_t = 2e6, c = 4e6, phi = 30 * std::numbers::pi / 180;
  {
    Pair p;
    make_pair(p, -1, 0, kw, sigma_t, c, phi);
    p.m.walls[0].ux = 1; // moves away: the spring pulls disk 1 along +x
    SequentiallyLinear sla(p.m, p.dofs, {0});
    const BondEvent e = sla.next_event();
    ASSERT_EQ(e.bonds.size(), 1u);
    EXPECT_EQ(e.kinds[0], BondBreak::tension);
    EXPECT_NEAR(e.lambda / (sigma_t * 2 * (1 / kw + 1 / kn)), 1.0, 1e-12);
  }
  {
    Pair p;
    make_pair(p, 0, -1, kw, sigma_t, c, phi); // pushes disk 1 down
    SequentiallyLinear sla(p.m, p.dofs, {0});
    const BondEvent e = sla.next_event();
    ASSERT_EQ(e.bonds.size(), 1u);
    // Disk 1 in equilibrium: F_n = 0, M = lj F_s, and F_s = -kw / (1 + kw (1/ks + lj^2/kb)).
    const BondedDiskLaw law(p.m.law);
    const BondFrame f = law.frame(p.m, 0);
    const double ks = p.m.law.ks, kb = law.bending_stiffness(f), lj = f.lj, w = 2;
    const double Fs = kw / (1 + kw * (1 / ks + lj * lj / kb));
    const double sigma = 2 * lj * Fs / (f.db * w); // the stretched sub-spring, per unit travel
    const double tension = sigma_t / sigma;
    const double shear = c / (Fs / w + sigma * std::tan(phi));
    EXPECT_NEAR(e.lambda / std::min(tension, shear), 1.0, 1e-12);
    EXPECT_EQ(e.kinds[0], tension < shear ? BondBreak::tension : BondBreak::shear);
    const auto F = sla.unit_bond_forces()[0];
    EXPECT_NEAR(std::abs(F.shear) / Fs, 1.0, 1e-12);
  }
  {
    // Pressed together with only a tensile strength, the pair never breaks.
    Pair p;
    make_pair(p, -1, 0, kw, sigma_t, INFINITY, 0);
    SequentiallyLinear sla(p.m, p.dofs, {0});
    EXPECT_TRUE(sla.next_event().bonds.empty());
  }
}

// After 20 events the factor changed by downdates solves the damaged network as a fresh
// factorisation of it does, and as the static solver does on the model without those bonds
// (and without the platen springs of the disks that came loose); refactoring every event gives
// the same events.
TEST(QuasiStatic, UpdatedFactorSolvesTheDamagedNetwork) {
  const CaseConfig c = parse_case(material("ucs_failure"), "ucs.toml");
  QuasiStaticSpecimen s;
  prepare_quasi_static(c, s);
  SequentiallyLinear sla(s.model, s.dofs, {s.pin});
  SequentiallyLinearOptions every;
  every.refactor_always = true;
  SequentiallyLinear fresh(s.model, s.dofs, {s.pin}, every);
  for (int k = 0; k < 20; ++k) {
    const BondEvent e = sla.next_event(), ef = fresh.next_event();
    ASSERT_FALSE(e.bonds.empty());
    EXPECT_EQ(e.bonds, ef.bonds) << "event " << k;
    EXPECT_NEAR(e.lambda / ef.lambda, 1.0, 1e-9) << "event " << k;
    ASSERT_EQ(sla.apply(e), "");
    ASSERT_EQ(fresh.apply(ef), "");
  }
  EXPECT_EQ(sla.updates(), 20) << "every event a low-rank change";
  EXPECT_EQ(sla.refactors(), 1);
  EXPECT_EQ(fresh.refactors(), 21);
  EXPECT_EQ(sla.broken_count(), fresh.broken_count());
  ASSERT_GE(sla.broken_count(), 20u);
  const SymmetricMatrix K = SequentiallyLinear::damaged_stiffness(
      s.model, s.dofs, sla.broken(), sla.grounded(), sla.released(), sla.intact_diagonal());
  CholmodSolver solver;
  solver.factor(K);
  const std::vector<double> u = s.dofs.expand(solver.solve(sla.unit_load()));
  EXPECT_LT(relative_difference(sla.unit_displacement(), u), 1e-10);
  // The static solver on the model without the broken bonds and the released platen springs,
  // the loose disks (no bond, no wall) given zero amplitude as mechanisms.
  Model damaged = without(s.model, sla.broken());
  damaged.wall_contacts.clear();
  for (std::size_t k = 0; k < s.model.wall_contacts.size(); ++k)
    if (!sla.released()[k]) damaged.wall_contacts.push_back(s.model.wall_contacts[k]);
  CholmodSolver other;
  StaticOptions zero;
  zero.zero_mechanisms = true;
  const StaticResult r = solve_static(damaged, s.dofs, other, zero);
  EXPECT_EQ(r.mechanism_particles,
            static_cast<std::size_t>(std::count(sla.grounded().begin(), sla.grounded().end(), 1)));
  EXPECT_LT(relative_difference(sla.unit_displacement(), r.u), 1e-10);
}

// The first event of the lattice is the load at which the static solver's bond forces (the walls
// displaced by it) first meet the explicit solver's criterion: just below it no bond breaks, just
// above it the event's bond does.
TEST(QuasiStatic, FirstEventIsWhereTheStaticSolutionMeetsTheCriterion) {
  const CaseConfig c = parse_case(material("brazilian", "jaw_width = 20.0\n"), "bz.toml");
  QuasiStaticSpecimen s;
  prepare_quasi_static(c, s);
  SequentiallyLinear sla(s.model, s.dofs, {s.pin});
  const BondEvent e = sla.next_event();
  ASSERT_FALSE(e.bonds.empty());
  const BondedDiskLaw law(s.model.law);
  for (const double scale : {1 - 1e-7, 1 + 1e-7}) {
    Model m = s.model;
    m.walls[1].uy = -e.lambda * scale;
    CholmodSolver solver;
    const StaticResult r = solve_static(m, s.dofs, solver);
    std::size_t breaking = 0;
    for (std::size_t b = 0; b < m.bonds.size(); ++b) {
      const BondFrame f = law.frame(m, b);
      const int i = m.bonds.i[b], j = m.bonds.j[b];
      const BondForce F = law.force(f, BondedDiskLaw::strain(f, &r.u[3 * i], &r.u[3 * j]));
      const double w = 2 * std::min(m.particles.radius[i], m.particles.radius[j]);
      if (law.breaks(f, F, w) != BondBreak::none) {
        ++breaking;
        EXPECT_EQ(b, e.bonds[0]);
      }
    }
    EXPECT_EQ(breaking, scale < 1 ? 0u : 1u) << "scale " << scale;
  }
}

// The intact specimen's modulus is the static UCS's E (Eq. 30) of the same specimen: the same
// walls on the same disks; E50 is that modulus when half the peak comes before the first break
// and below it after.
TEST(QuasiStatic, ModulusIsTheStaticSolversE) {
  const CaseConfig c = parse_case(material("ucs_failure"), "ucs.toml");
  const QuasiStaticRun run = run_quasi_static_case(c, {});
  CaseConfig elastic = c;
  elastic.test.type = "ucs";
  elastic.test.method = "explicit";
  const StaticRun st = run_static_case(elastic, "");
  EXPECT_NEAR(run.modulus / st.measures.E, 1.0, 1e-9) << run.modulus << " vs " << st.measures.E;
  const auto& j = run.summary.at("strength");
  const double first = j.at("first_break_stress").get<double>();
  if (first >= 0.5 * run.peak_stress)
    EXPECT_EQ(run.E50, run.modulus);
  else
    EXPECT_LT(run.E50, run.modulus);
  EXPECT_EQ(run.summary.at("stopped_by"), "post_peak") << run.summary.dump();
  EXPECT_GT(run.summary.at("broken_bonds").get<std::size_t>(),
            j.at("broken_at_peak").get<std::size_t>());
  // The saw-tooth: each event's point lies on the damaged network's secant through the origin,
  // and the stress after a break is below the stress at it.
  for (const QuasiStaticEvent& e : run.events)
    EXPECT_LT(e.stress_after, e.stress);
}

// The same events on a rerun and on another thread count.
TEST(QuasiStatic, RerunsRepeatTheEvents) {
  const CaseConfig c = parse_case(material("ucs_failure"), "ucs.toml");
  const int threads = omp_get_max_threads();
  const QuasiStaticRun a = run_quasi_static_case(c, {});
  omp_set_num_threads(threads > 1 ? 1 : 2);
  const QuasiStaticRun b = run_quasi_static_case(c, {});
  omp_set_num_threads(threads);
  ASSERT_EQ(a.events.size(), b.events.size());
  ASSERT_GT(a.events.size(), 10u);
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    EXPECT_EQ(a.events[k].bonds, b.events[k].bonds) << k;
    EXPECT_EQ(a.events[k].travel, b.events[k].travel) << k;
  }
}

TEST(QuasiStatic, RefusesWhatItCannotRun) {
  auto message = [](const std::string& text) {
    try {
      run_quasi_static_case(parse_case(text, "bad.toml"), {});
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(material("ucs")).find("is for the strength tests"), std::string::npos);
  EXPECT_NE(message(material("ucs_failure") + "[solver]\ntype = \"petsc\"\n").find("CHOLMOD"),
            std::string::npos);
  EXPECT_NE(message(material("ucs_failure") + "[loads]\ngravity = 9.81\n").find("loads.gravity"),
            std::string::npos);
  const std::string unbreakable =
      test::rock_case(80, 160) + "[test]\ntype = \"ucs_failure\"\nmethod = \"quasi_static\"\n";
  EXPECT_NE(message(unbreakable).find("bonds that can break"), std::string::npos);
}

// The run writes what the explicit strength tests write: one history row per event, the frames,
// the fragments and summary.json with the strength block; `bdem explicit`'s path refuses it.
TEST(QuasiStatic, WritesTheStrengthTestsOutputs) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("bdem_quasi_static_" + std::to_string(getpid()));
  const CaseConfig c = parse_case(material("ucs_failure"), "ucs.toml");
  ExplicitRunOptions o;
  o.out_dir = dir.string();
  const QuasiStaticRun run = run_quasi_static_case(c, o);
  std::ifstream history(dir / "history.csv");
  std::string line;
  std::size_t rows = 0;
  std::getline(history, line);
  EXPECT_EQ(line.rfind("event,platen_travel,strain,stress,force,stress_after", 0), 0u) << line;
  while (std::getline(history, line))
    ++rows;
  EXPECT_EQ(rows, run.events.size());
  for (const char* f : {"result.h5", "result.xdmf", "fragments.csv", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const auto& j = run.summary;
  EXPECT_EQ(j.at("method"), "quasi_static");
  EXPECT_EQ(j.at("events").at("count").get<std::size_t>(), run.events.size());
  EXPECT_EQ(j.at("strength").at("peak_stress").get<double>(), run.peak_stress);
  std::filesystem::remove_all(dir);
}

namespace {
// Four bonded disks in a square between a bottom wall and a top wall displaced down by 1 m, the
// bottom left disk pinned in x.
struct Square {
  Model m;
  DofMap dofs{4, true};
  std::size_t bond(int i, int j) const {
    for (std::size_t b = 0; b < m.bonds.size(); ++b)
      if (m.bonds.i[b] == i && m.bonds.j[b] == j) return b;
    throw std::logic_error("no such bond");
  }
};
void make_square(Square& s) {
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {2.0, 0.0}, {0.0, 2.0}, {2.0, 2.0}})
    s.m.particles.add(x, y, 1, 2700);
  s.m.bonds = find_bonds(s.m.particles, 0.01);
  s.m.law = test::lattice_law(0.5, 0.5);
  s.m.law.tensile_strength = 1e6;
  s.m.walls = {Wall{"bottom", 0, 1, -1, 1e9, 0, 0}, Wall{"top", 0, -1, -3, 1e9, 0, -1}};
  s.m.wall_contacts = find_wall_contacts(s.m.particles, s.m.walls, 1e-6);
  s.dofs = test::pinned_dofs(s.m, true, {{0, 0}});
}
BondEvent breaking(std::vector<std::size_t> bonds) {
  BondEvent e;
  e.lambda = 1;
  e.bonds = std::move(bonds);
  e.kinds.assign(e.bonds.size(), BondBreak::tension);
  return e;
}
} // namespace

// A column cut off from the pinned disk but held between both platens is a mechanism: the event
// is refused with the reason and the state kept. A disk cut loose under one platen carries
// nothing: its platen spring goes, it is grounded, and the rest solves as the static solver
// solves the model without it.
TEST(QuasiStatic, LooseFragmentsAreGroundedOrStopTheRun) {
  Square s;
  make_square(s);
  ASSERT_EQ(s.m.bonds.size(), 4u);
  ASSERT_EQ(s.m.wall_contacts.size(), 4u);
  {
    SequentiallyLinear sla(s.m, s.dofs, {0});
    const std::vector<double> before = sla.unit_displacement();
    const std::string why = sla.apply(breaking({s.bond(0, 1), s.bond(2, 3)}));
    EXPECT_NE(why.find("mechanism"), std::string::npos) << why;
    EXPECT_EQ(sla.broken_count(), 0u);
    EXPECT_LT(relative_difference(sla.unit_displacement(), before), 1e-12);
  }
  SequentiallyLinear sla(s.m, s.dofs, {0});
  ASSERT_EQ(sla.apply(breaking({s.bond(1, 3), s.bond(2, 3)})), "");
  EXPECT_EQ(sla.grounded(), (std::vector<std::uint8_t>{0, 0, 0, 1}));
  EXPECT_EQ(std::count(sla.released().begin(), sla.released().end(), 1), 1);
  Model damaged = without(s.m, sla.broken());
  std::erase_if(damaged.wall_contacts, [](const WallContact& c) { return c.particle == 3; });
  // The loose disk held at zero (it has no spring left to solve for).
  const DofMap held = test::pinned_dofs(s.m, true, {{0, 0}, {3, 0}, {3, 1}, {3, 2}});
  CholmodSolver solver;
  const StaticResult r = solve_static(damaged, held, solver);
  EXPECT_LT(relative_difference(sla.unit_displacement(), r.u), 1e-10);
  EXPECT_NEAR(sla.unit_reactions()[1].normal / r.reactions[1].normal, 1.0, 1e-10);
}
