// The explicit DLSM (interactions/dlsm_dynamics): its four passes give the forces of the static
// interaction's action (the gradient of the same energy), to round-off; and a damped explicit run
// of a block between UCS platens comes to rest at the static (CHOLMOD) answer.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "explicit/ExplicitSolver.hpp"
#include "interactions/dlsm.hpp"
#include "interactions/dlsm_dynamics.hpp"
#include "model/CubicPacking.hpp"
#include "model/SavedState.hpp"
#include "solvers/CholmodSolver.hpp"
#include "statics/StaticSolve.hpp"
#include "tests/builders.hpp"

using namespace bdem;

namespace {

TEST(DlsmExplicit, ForcesAreMinusTheStaticActionAndEnergiesAgree) {
  const Model m = test::cubic_dlsm_model(4, 5, 3, 0.3);
  const std::size_t n = m.particles.size();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1e-3, 1e-3);
  std::vector<double> u(3 * n), by[3];
  for (double& v : u)
    v = U(rng);
  for (int c = 0; c < 3; ++c) {
    by[c].resize(n);
    for (std::size_t p = 0; p < n; ++p)
      by[c][p] = u[3 * p + c];
  }
  MotionState s;
  s.n = n, s.components = 3;
  s.x0[0] = m.particles.x.data(), s.x0[1] = m.particles.y.data(), s.x0[2] = m.particles.z.data();
  for (int c = 0; c < 3; ++c)
    s.u[c] = s.v[c] = by[c].data();
  DlsmDynamics d(m);
  d.start_from(s, std::vector<BondForce>(m.bonds.size()));
  std::vector<double> f(3 * n, 0.0);
  d.gather(0, n, f.data());

  const DlsmBonds law(m);
  std::vector<double> r(3 * n, 0.0);
  double energy = 0, most = 0;
  for (std::size_t k = 0; k < law.size(); ++k) {
    law.add_internal_force(k, u.data(), r.data());
    energy += law.energy(k, u.data());
  }
  for (double v : r)
    most = std::max(most, std::abs(v));
  ASSERT_GT(most, 0);
  for (std::size_t i = 0; i < 3 * n; ++i)
    EXPECT_NEAR(f[i], -r[i], 1e-12 * most) << i;
  const std::vector<BondForce> F = d.forces();
  for (std::size_t k = 0; k < law.size(); ++k) {
    const BondForce G = law.force(k, u.data());
    EXPECT_NEAR(F[k].normal, G.normal, 1e-12 * most) << k;
    EXPECT_NEAR(F[k].shear, G.shear, 1e-12 * most) << k;
  }
  // update() returns the energy at the step's start: the state start_from was given.
  EXPECT_NEAR(d.update(s, 1.0), energy, 1e-12 * energy);
}

TEST(DlsmExplicit, RefusesThePairReading) {
  Model m = test::cubic_dlsm_model(3, 3, 3, 0.2);
  m.law.dlsm_shear = DlsmShear::Pair;
  try {
    DlsmDynamics d(m);
    ADD_FAILURE() << "the explicit DLSM took the pair reading";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bonds.dlsm_shear"), std::string::npos) << e.what();
  }
}

TEST(DlsmExplicit, ADampedRunComesToRestAtTheStaticAnswer) {
  for (const double r : {0.2, -0.2}) {
    Model m = test::cubic_dlsm_model(4, 6, 4, r);
    test::add_ucs_walls(m, m.law.kn, -0.02, 1e-6);
    const DofMap dofs = test::pressed_cubic_dofs(m, 4, 6, 4);
    CholmodSolver solver("amd");
    const StaticResult st = solve_static(m, dofs, solver);

    ExplicitParams p;
    p.damping = 0.7;
    ExplicitSolver e(m, dofs, p);
    for (std::size_t w = 0; w < m.walls.size(); ++w) // the platens start where they end
      e.set_wall_displacement(w, m.walls[w].ux, m.walls[w].uy);
    long steps = 0;
    do {
      e.step();
    } while (++steps < 50000 && !(steps > 100 && e.unbalanced_ratio() < 1e-9));
    ASSERT_LT(e.unbalanced_ratio(), 1e-9) << "r " << r << " not at rest after " << steps;
    const std::vector<double> u = e.displacement();
    double diff = 0, size = 0;
    for (std::size_t i = 0; i < u.size(); ++i)
      diff += (u[i] - st.u[i]) * (u[i] - st.u[i]), size += st.u[i] * st.u[i];
    EXPECT_LT(std::sqrt(diff / size), 1e-6) << "r " << r << ", " << steps << " steps";
    // The energy books close: the platens' work went into the springs and the damping.
    const EnergyBalance b = e.energy();
    EXPECT_LT(std::abs(b.unaccounted()), 1e-6 * (b.initial + std::abs(b.work))) << "r " << r;
  }
}

// The shear forces are not stored a step but recomputed from the strains: a copy restored from a
// checkpoint has no strains, so until its next step it must report (and save again) the saved
// ones; after a step at the same displacements it must agree with the original.
TEST(DlsmExplicit, ARestoredCopyReportsTheSavedForcesUntilItsNextStep) {
  const Model m = test::cubic_dlsm_model(4, 5, 3, 0.3);
  const std::size_t n = m.particles.size(), nb = m.bonds.size();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1e-3, 1e-3);
  std::vector<double> by[3];
  MotionState s;
  s.n = n, s.components = 3;
  for (int c = 0; c < 3; ++c) {
    by[c].resize(n);
    for (double& v : by[c])
      v = U(rng);
    s.u[c] = s.v[c] = by[c].data();
  }
  DlsmDynamics d(m);
  d.start_from(s, std::vector<BondForce>(nb));
  SavedState saved;
  d.save(saved);
  saved.put("run/energies", std::vector<double>{0, 0, 0, d.mean_force()});
  const std::vector<double>& shear = saved.reals("bonds/dlsm_shear");
  ASSERT_EQ(shear.size(), 3 * nb);

  DlsmDynamics e(m);
  e.restore(saved);
  const std::vector<BondForce> F = d.forces(), G = e.forces();
  double most = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    const double* v = &shear[3 * k];
    EXPECT_EQ(F[k].shear, std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])) << k;
    EXPECT_EQ(G[k].normal, F[k].normal) << k;
    EXPECT_EQ(G[k].shear, F[k].shear) << k;
    most = std::max(most, F[k].shear);
  }
  ASSERT_GT(most, 0);
  SavedState again;
  e.save(again);
  EXPECT_EQ(again.reals("bonds/dlsm_shear"), shear);
  EXPECT_EQ(again.reals("bonds/dlsm_force"), saved.reals("bonds/dlsm_force"));
  EXPECT_EQ(e.mean_force(), d.mean_force());

  EXPECT_EQ(e.update(s, 1.0), d.update(s, 1.0)); // the energy at the step's start
  const std::vector<BondForce> H = e.forces();
  for (std::size_t k = 0; k < nb; ++k)
    EXPECT_EQ(H[k].shear, F[k].shear) << k;
}

} // namespace
