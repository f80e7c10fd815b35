// From nothing to a solved static state: triangle packings of 1e4, 1e5, 1e6 particles (dGap 0.01 d,
// ks/kn = 0.2), UCS walls. Prints one JSON object per size with the seconds of every phase, the
// factor's size and flop rate, and the peak resident memory.
//   build/release/bench/bench_static [--sizes 1e4,1e5,1e6]
//                                    [--ordering geometric|nested_dissection|amd|cholmod]
//                                    [--solver cholmod|petsc] [--petsc "-ksp_rtol 1e-8 ..."]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/process.hpp"
#include "assembly/assemble_stiffness.hpp"
#include "cases/UcsTest.hpp"
#include "model/TrianglePacking.hpp"
#include "solvers/CholmodSolver.hpp"
#include "solvers/PetscSolver.hpp"

using namespace bdem;
using Clock = std::chrono::steady_clock;

static double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

static double peak_rss_gb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1048576.0; // kilobytes on Linux
}

int main(int argc, char** argv) {
  use_huge_pages(argv);
  std::vector<double> sizes = {1e4, 1e5, 1e6};
  std::string ordering = "geometric", solver = "cholmod", petsc_options;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--sizes") && a + 1 < argc) {
      sizes.clear();
      std::stringstream s(argv[++a]);
      for (std::string t; std::getline(s, t, ',');)
        sizes.push_back(std::stod(t));
    } else if (!std::strcmp(argv[a], "--ordering") && a + 1 < argc) {
      ordering = argv[++a];
    } else if (!std::strcmp(argv[a], "--solver") && a + 1 < argc) {
      solver = argv[++a];
    } else if (!std::strcmp(argv[a], "--petsc") && a + 1 < argc) {
      petsc_options = argv[++a];
    } else {
      std::fprintf(
          stderr,
          "usage: %s [--sizes 1e4,1e5,1e6] [--ordering geometric|nested_dissection|amd|cholmod]"
          " [--solver cholmod|petsc] [--petsc OPTIONS]\n",
          argv[0]);
      return 2;
    }
  }
  if (solver != "cholmod" && solver != "petsc") {
    std::fprintf(stderr, "unknown --solver '%s' (cholmod or petsc)\n", solver.c_str());
    return 2;
  }
  if (!petsc_options.empty()) petsc_insert_options(petsc_options);
  for (double target : sizes) {
    // Two rows hold 2N - 1 disks, so N rows of N hold about N^2 - N/2.
    const int N = static_cast<int>(std::lround(std::sqrt(target)));
    nlohmann::json j;
    const auto t_all = Clock::now();
    auto t = Clock::now();
    TrianglePacking tp;
    tp.n = tp.rows = N;
    Model m;
    m.particles = tp.build();
    j["seconds"]["packing"] = since(t);
    t = Clock::now();
    m.bonds = find_bonds(m.particles, 0.01 * tp.diameter);
    j["seconds"]["bonds"] = since(t);
    m.law.kn = 1e9;
    m.law.ks = 0.2e9;
    const UcsTest ucs(0.01, 1e9, triangle_measure_row_y(tp.diameter, N));
    ucs.apply(m);
    const DofMap dofs = ucs.dofs(m);
    t = Clock::now();
    StiffnessAssembler a(m, dofs);
    a.assemble();
    const auto f = a.wall_load();
    j["seconds"]["assembly"] = since(t);
    const auto made = make_solver({solver, ordering});
    LinearSolver& s = *made;
    s.analyse(a.matrix());
    s.factor(a.matrix()); // PETSc: matrix fill and preconditioner set-up
    const auto x = s.solve(f);
    j["seconds"]["analyse"] = s.stats().analyse_seconds;
    j["seconds"]["factor"] = s.stats().factor_seconds;
    j["seconds"]["solve"] = s.stats().solve_seconds;
    j["seconds"]["total"] = since(t_all);
    const auto Kx = a.matrix().multiply(x);
    double r = 0, fn = 0;
    for (long k = 0; k < a.matrix().n; ++k)
      r += (Kx[k] - f[k]) * (Kx[k] - f[k]), fn += f[k] * f[k];
    j["particles"] = m.particles.size();
    j["bonds"] = m.bonds.size();
    j["dofs"] = a.matrix().n;
    j["nnz_K"] = a.matrix().nnz();
    j["nnz_L"] = s.stats().factor_nnz;
    j["factor_gflops"] = s.stats().factor_flops / 1e9;
    j["factor_gflop_per_s"] = s.stats().factor_flops / 1e9 / s.stats().factor_seconds;
    j["solver"] = solver;
    j["ordering"] = s.stats().ordering;
    if (solver == "petsc") {
      j["iterations"] = s.stats().iterations;
      j["ksp_residual"] = s.stats().residual;
    }
    const char* tun = std::getenv("GLIBC_TUNABLES");
    j["huge_pages"] = tun && std::strstr(tun, "glibc.malloc.hugetlb=1") != nullptr;
    j["residual"] = std::sqrt(r / fn);
    j["peak_rss_gb"] = peak_rss_gb();
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
  }
  return 0;
}
