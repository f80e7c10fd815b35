// The DLSM's static solve without assembling K (statics/matrix_free_solve: PETSc CG on the law's
// action, preconditioned on the pairwise stand-in) on Cubic-II blocks between the UCS platens
// (drivers/Ucs3dTest, plane stress, as `bdem static` on a cubic case): where the time goes and the
// iterations, one JSON line per block and ks/kn. PETSc options through PETSC_OPTIONS (e.g.
// "-bdem_pc_type gamg"). For peak memory run one block per process (the RSS only grows).
//   build/release/bench/bench_dlsm_static [--blocks 10x12x10,100x100x20] [--ratios 0.2,0,-0.2]
//                                          [--pc-shear 1] [--cholmod]
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "assembly/MatrixFreeStiffness.hpp"
#include "bench/bench_args.hpp"
#include "drivers/Ucs3dTest.hpp"
#include "linalg/blas_threads.hpp"
#include "model/CubicPacking.hpp"
#include "solvers/CholmodSolver.hpp"
#include "solvers/PetscSolver.hpp"
#include "statics/matrix_free_solve.hpp"

using namespace bdem;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
double peak_rss_gb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1048576.0; // kilobytes on Linux
}
struct Block {
  int nx, ny, nz;
};
std::vector<Block> blocks_of(const char* s) {
  std::vector<Block> b;
  std::stringstream in(s);
  for (std::string t; std::getline(in, t, ',');) {
    Block k{};
    if (std::sscanf(t.c_str(), "%dx%dx%d", &k.nx, &k.ny, &k.nz) != 3)
      throw std::invalid_argument("--blocks: NXxNYxNZ, comma-separated");
    b.push_back(k);
  }
  return b;
}
} // namespace

int main(int argc, char** argv) {
  blas_serial_by_default(); // as the CLI runs it (linalg/blas_threads.hpp)
  std::vector<Block> blocks = {{10, 12, 10}, {20, 22, 20}};
  std::vector<double> ratios = {0.2};
  double pc_shear = MatrixFreeOptions{}.shear_fraction;
  bool cholmod = false;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--blocks") && a + 1 < argc) {
      blocks = blocks_of(argv[++a]);
    } else if (!std::strcmp(argv[a], "--ratios") && a + 1 < argc) {
      ratios = bench::number_list(argv[++a]);
    } else if (!std::strcmp(argv[a], "--pc-shear") && a + 1 < argc) {
      pc_shear = std::stod(argv[++a]);
    } else if (!std::strcmp(argv[a], "--cholmod")) {
      cholmod = true;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--blocks 10x12x10,...] [--ratios 0.2,0,-0.2] [--pc-shear F] "
                   "[--cholmod]\n",
                   argv[0]);
      return 2;
    }
  }
  for (const Block& b : blocks)
    for (double r : ratios) {
      const auto start = Clock::now();
      CubicPacking c;
      c.nx = b.nx, c.ny = b.ny, c.nz = b.nz, c.diameter = 20;
      Model m;
      m.particles = c.build();
      m.bonds = c.bonds();
      m.law.name = "dlsm";
      m.law.kn = 1e9, m.law.ks = r * 1e9, m.law.dwr = 0;
      m.layout = DofLayout::point3d();
      const Ucs3dTest test(0.01, 1e9, false);
      test.apply(m);
      const DofMap dofs = test.dofs(m);
      nlohmann::json j;
      j["block"] = {b.nx, b.ny, b.nz};
      j["particles"] = m.particles.size();
      j["bonds"] = m.bonds.size();
      j["unknowns"] = dofs.size();
      j["ks_ratio"] = r;
      j["pc_shear"] = pc_shear;
      j["seconds"]["model"] = since(start);
      PetscSolver petsc;
      MatrixFreeOptions o;
      o.shear_fraction = pc_shear;
      auto t0 = Clock::now();
      const StaticResult s = solve_static_matrix_free(m, dofs, petsc, o);
      j["seconds"]["solve_static"] = since(t0);
      j["seconds"]["operator_and_stand_in"] = s.assemble_seconds - s.stats.assemble_seconds;
      j["seconds"]["stand_in_fill"] = s.stats.assemble_seconds;
      j["seconds"]["structure"] = s.stats.analyse_seconds;
      j["seconds"]["pc_setup"] = s.stats.factor_seconds;
      j["seconds"]["mechanism_check"] = s.stats.probe_seconds;
      j["seconds"]["krylov"] = s.stats.solve_seconds;
      j["seconds"]["checks"] = s.check_seconds;
      j["seconds"]["total"] = since(start);
      // One application of K by itself, for iterations x matvec.
      const MatrixFreeStiffness K(m, dofs);
      std::vector<double> x(static_cast<std::size_t>(K.size()), 1e-3), y(x.size());
      K.apply(x.data(), y.data());
      t0 = Clock::now();
      for (int k = 0; k < 5; ++k)
        K.apply(x.data(), y.data());
      j["seconds"]["one_matvec"] = since(t0) / 5;
      j["iterations"] = s.stats.iterations;
      j["mechanism_check_iterations"] = s.stats.probe_iterations;
      j["residual"] = s.residual;
      j["force_residual"] = s.force_residual;
      j["ordering"] = s.stats.ordering;
      j["peak_rss_gb"] = peak_rss_gb();
      if (cholmod) {
        CholmodSolver direct("geometric");
        t0 = Clock::now();
        const StaticResult d = solve_static(m, dofs, direct);
        j["cholmod"]["seconds"] = since(t0);
        double e = 0, n = 0;
        for (std::size_t i = 0; i < d.u.size(); ++i)
          e += (d.u[i] - s.u[i]) * (d.u[i] - s.u[i]), n += d.u[i] * d.u[i];
        j["cholmod"]["u_relative_l2"] = std::sqrt(e / n);
        j["cholmod"]["peak_rss_gb"] = peak_rss_gb();
      }
      std::printf("%s\n", j.dump().c_str());
      std::fflush(stdout);
    }
  return 0;
}
