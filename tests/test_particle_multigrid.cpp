// bdem's finest multigrid level (the PC type bdempmg, picked as any PC type is) on matrices built
// here, where the answer is known: particles held only by springs to the ground (each its own
// aggregate, whose rotation mode depends on its translations: the dropped-column path) and a
// chain of bonded particles (aggregates of a 2-ring: five particles of a chain).
#include <gtest/gtest.h>

#include <petscksp.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "parallel/petsc_runtime.hpp"
#include "solvers/particle_multigrid.hpp"

using namespace bdem;

namespace {

// A bs = 2 matrix of n particles at x = 10 p on one rank's communicator, with the rigid-body
// near-null space (x, y translations, rotation about the origin).
struct System {
  Mat A = nullptr;
  KSP ksp = nullptr;
  Vec x = nullptr, b = nullptr;
  explicit System(PetscInt n) {
    petsc_ensure_initialized();
    MatCreate(PETSC_COMM_SELF, &A);
    MatSetSizes(A, 2 * n, 2 * n, 2 * n, 2 * n);
    MatSetBlockSize(A, 2);
    MatSetType(A, MATAIJ);
    MatSeqAIJSetPreallocation(A, 6, nullptr);
  }
  void finish() {
    MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY);
    MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY);
    PetscInt n = 0;
    MatGetSize(A, &n, nullptr);
    std::vector<Vec> v(3);
    for (int m = 0; m < 3; ++m) {
      MatCreateVecs(A, &v[m], nullptr);
      for (PetscInt p = 0; p < n / 2; ++p) {
        const double xp = 10.0 * p, yp = 0.0;
        const double ux = m == 0 ? 1 : m == 1 ? 0 : -yp, uy = m == 0 ? 0 : m == 1 ? 1 : xp;
        VecSetValue(v[m], 2 * p, ux, INSERT_VALUES);
        VecSetValue(v[m], 2 * p + 1, uy, INSERT_VALUES);
      }
      VecAssemblyBegin(v[m]);
      VecAssemblyEnd(v[m]);
    }
    MatNullSpace nsp = orthonormal_null_space(PETSC_COMM_SELF, v);
    MatSetNearNullSpace(A, nsp);
    MatNullSpaceDestroy(&nsp);
    MatCreateVecs(A, &x, &b);
    KSPCreate(PETSC_COMM_SELF, &ksp);
    KSPSetType(ksp, KSPCG);
    KSPSetOperators(ksp, A, A);
    KSPSetTolerances(ksp, 1e-12, PETSC_DEFAULT, PETSC_DEFAULT, 200);
    KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED);
  }
  /// The KSP's PC as the registered type, set up for A: what it built. The type is set in code,
  /// or picked by name from the options (-<prefix>pc_type bdempmg) as any PETSc type is.
  ParticleMultigridInfo set_up_particle_multigrid(const char* options_prefix = nullptr) {
    register_particle_multigrid();
    PC pc = nullptr;
    KSPGetPC(ksp, &pc);
    if (options_prefix) {
      const std::string name = std::string("-") + options_prefix + "pc_type";
      KSPSetOptionsPrefix(ksp, options_prefix);
      PetscOptionsSetValue(nullptr, name.c_str(), PCBDEMPMG);
      EXPECT_EQ(KSPSetFromOptions(ksp), 0);
      PetscOptionsClearValue(nullptr, name.c_str());
    } else {
      EXPECT_EQ(PCSetType(pc, PCBDEMPMG), 0);
    }
    EXPECT_EQ(KSPSetUp(ksp), 0);
    PCType type = nullptr;
    PCGetType(pc, &type);
    EXPECT_STREQ(type, PCBDEMPMG);
    ParticleMultigridInfo info;
    EXPECT_TRUE(particle_multigrid_info(pc, info));
    return info;
  }
  ~System() {
    KSPDestroy(&ksp);
    VecDestroy(&x);
    VecDestroy(&b);
    MatDestroy(&A);
  }
  System(const System&) = delete;
  System& operator=(const System&) = delete;
};

} // namespace

TEST(ParticleMultigrid, GroundedParticlesAreTheirOwnAggregatesAndSolveExactly) {
  const PetscInt n = 40;
  System s(n);
  for (PetscInt r = 0; r < 2 * n; ++r)
    MatSetValue(s.A, r, r, 1e6 * (1 + r % 7), INSERT_VALUES);
  s.finish();
  const ParticleMultigridInfo info = s.set_up_particle_multigrid();
  EXPECT_EQ(info.aggregates, n);      // no couplings: every particle alone
  EXPECT_EQ(info.dropped_columns, n); // the rotation of one point is a translation
  EXPECT_EQ(info.coarse_rows, 3 * n);
  for (PetscInt r = 0; r < 2 * n; ++r)
    VecSetValue(s.b, r, std::cos(0.3 * r), INSERT_VALUES);
  VecAssemblyBegin(s.b);
  VecAssemblyEnd(s.b);
  ASSERT_EQ(KSPSolve(s.ksp, s.b, s.x), 0);
  KSPConvergedReason why;
  KSPGetConvergedReason(s.ksp, &why);
  EXPECT_GT(why, 0);
  const PetscScalar* x = nullptr;
  VecGetArrayRead(s.x, &x);
  for (PetscInt r = 0; r < 2 * n; ++r)
    EXPECT_NEAR(x[r], std::cos(0.3 * r) / (1e6 * (1 + r % 7)), 1e-14) << r;
  VecRestoreArrayRead(s.x, &x);
}

TEST(ParticleMultigrid, ChainOfBondedParticlesSolvesLikeTheSprings) {
  // Axial springs k between neighbours (x unknowns), y held by ground springs, the first
  // particle's x too: pulled at the last one by F, particle p moves F (p + 1) / k... plus the
  // ground spring's share, so compare with the tridiagonal solve done here.
  const PetscInt n = 60;
  const double k = 2e8, g = 1e7;
  System s(n);
  std::vector<double> diag(n, 0.0);
  for (PetscInt p = 0; p + 1 < n; ++p) {
    MatSetValue(s.A, 2 * p, 2 * (p + 1), -k, INSERT_VALUES);
    MatSetValue(s.A, 2 * (p + 1), 2 * p, -k, INSERT_VALUES);
    diag[p] += k, diag[p + 1] += k;
  }
  diag[0] += g;
  for (PetscInt p = 0; p < n; ++p) {
    MatSetValue(s.A, 2 * p, 2 * p, diag[p], INSERT_VALUES);
    MatSetValue(s.A, 2 * p + 1, 2 * p + 1, g, INSERT_VALUES);
  }
  s.finish();
  const ParticleMultigridInfo info = s.set_up_particle_multigrid("chain_");
  // A root takes itself and two neighbours each side: n / 5 aggregates.
  EXPECT_EQ(info.aggregates, n / 5);
  EXPECT_EQ(info.dropped_columns, 0);
  // -ksp_view shows what it built, under the KSP's prefix.
  const std::string path = testing::TempDir() + "bdem_pmg_view.txt";
  PetscViewer viewer = nullptr;
  PetscViewerCreate(PETSC_COMM_SELF, &viewer);
  PetscViewerSetType(viewer, PETSCVIEWERASCII);
  PetscViewerFileSetMode(viewer, FILE_MODE_WRITE);
  PetscViewerFileSetName(viewer, path.c_str());
  KSPView(s.ksp, viewer);
  PetscViewerDestroy(&viewer);
  std::ifstream in(path);
  const std::string view((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(path.c_str());
  EXPECT_NE(view.find("PC Object: (chain_)"), std::string::npos) << view;
  EXPECT_NE(view.find("type: bdempmg"), std::string::npos) << view;
  EXPECT_NE(view.find("bdem particle multigrid: 12 aggregates, 36 coarse rows"), std::string::npos)
      << view;
  const double F = 1e6;
  VecSet(s.b, 0.0);
  VecSetValue(s.b, 2 * (n - 1), F, INSERT_VALUES);
  VecAssemblyBegin(s.b);
  VecAssemblyEnd(s.b);
  ASSERT_EQ(KSPSolve(s.ksp, s.b, s.x), 0);
  PetscInt its = 0;
  KSPGetIterationNumber(s.ksp, &its);
  EXPECT_LT(its, 30);
  // The chain is a series of springs from the ground one: every spring carries F.
  const PetscScalar* x = nullptr;
  VecGetArrayRead(s.x, &x);
  for (PetscInt p = 0; p < n; ++p) {
    const double expected = F / g + F * p / k;
    EXPECT_NEAR(x[2 * p], expected, 1e-9 * expected) << p;
    EXPECT_NEAR(x[2 * p + 1], 0.0, 1e-12) << p;
  }
  VecRestoreArrayRead(s.x, &x);
}
