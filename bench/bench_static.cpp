// From nothing to a solved static state through the product's own path (run_static_case: the
// packing, bonds, UCS walls and the solver a case file would pick), for triangle lattices
// (dGap 0.01 d) or random packings (radii in [Rmin, 2 Rmin], CN 5 by bonds.target_cn, rattlers
// removed), ks/kn = 0.2. Prints one JSON object per size: seconds of every phase, iterations,
// residuals and the peak resident memory of every rank.
//   build/release/bench/bench_static [--sizes 1e4,1e5,1e6] [--packing triangle|random]
//       [--solver cholmod|petsc] [--petsc "-ksp_rtol 1e-8 ..."] [--ordering geometric|...]
//   mpirun -n 2 build/release/bench/bench_static --solver petsc --sizes 4e6
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/resource.h>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/process.hpp"
#include "bench/bench_args.hpp"
#include "drivers/run_case.hpp"
#include "linalg/blas_threads.hpp"
#include "solvers/PetscSolver.hpp"

using namespace bdem;

namespace {

double peak_rss_gb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1048576.0; // kilobytes on Linux
}

// A case file for about `target` particles.
std::string case_text(const std::string& packing, double target, const std::string& solver,
                      const std::string& ordering) {
  std::string t;
  if (packing == "triangle") {
    // Two rows hold 2N - 1 disks, so N rows of N hold about N^2 - N/2.
    const long N = std::lround(std::sqrt(target));
    t = "[packing]\ntype = \"triangle\"\nN = " + std::to_string(N) +
        "\ndiameter = 20.0\n[bonds]\ngap = 0.2\n";
  } else {
    // A square box holding `target` disks at a solid fraction of 0.825: E[r^2] = 7/3 Rmin^2.
    const double rmin = 5.2767, side = std::sqrt(target * M_PI * 7.0 / 3.0 * rmin * rmin / 0.825);
    t = "[packing]\ntype = \"random\"\nwidth = " + std::to_string(side) +
        "\nheight = " + std::to_string(side) + "\nrmin = " + std::to_string(rmin) +
        "\nrmax = " + std::to_string(2 * rmin) +
        "\nseed = 1\nfraction = 0.825\n[bonds]\ntarget_cn = 5.0\nrattlers = \"remove\"\n";
  }
  t += "kn = 1e9\nks_ratio = 0.2\n[test]\ndisplacement = 0.01\n[solver]\ntype = \"" + solver +
       "\"\nordering = \"" + ordering + "\"\n";
  return t;
}

} // namespace

int main(int argc, char** argv) {
  use_huge_pages(argv);
  blas_serial_by_default();        // as the CLI runs it (linalg/blas_threads.hpp)
  petsc_remember_args(argc, argv); // keeps mpirun's arguments for PETSc's start
  std::vector<double> sizes = {1e4, 1e5, 1e6};
  std::string ordering = "geometric", solver = "cholmod", packing = "triangle", petsc_options;
  for (int a = 1; a < argc; ++a) {
    const auto is = [&](const char* flag) { return !std::strcmp(argv[a], flag) && a + 1 < argc; };
    if (is("--sizes"))
      sizes = bench::number_list(argv[++a]);
    else if (is("--ordering"))
      ordering = argv[++a];
    else if (is("--solver"))
      solver = argv[++a];
    else if (is("--packing"))
      packing = argv[++a];
    else if (is("--petsc"))
      petsc_options = argv[++a];
    else {
      std::fprintf(stderr,
                   "usage: %s [--sizes 1e4,1e5,1e6] [--packing triangle|random]"
                   " [--solver cholmod|petsc] [--petsc OPTIONS]"
                   " [--ordering geometric|nested_dissection|amd|cholmod]\n",
                   argv[0]);
      return 2;
    }
  }
  if ((solver != "cholmod" && solver != "petsc") ||
      (packing != "triangle" && packing != "random")) {
    std::fprintf(stderr, "--solver is cholmod or petsc, --packing triangle or random\n");
    return 2;
  }
  if (solver == "cholmod" && mpi_world_size() > 1) {
    std::fprintf(stderr, "CHOLMOD runs on one process: use --solver petsc under mpirun\n");
    return 2;
  }
  if (solver == "petsc") petsc_ensure_initialized();
  if (!petsc_options.empty()) petsc_insert_options(petsc_options);
  for (double target : sizes) {
    const CaseConfig c =
        parse_case(case_text(packing, target, solver, ordering), "bench_static.toml", {});
    StaticRun run;
    try {
      run = run_static_case(c, "");
    } catch (const std::exception& e) {
      if (is_output_rank())
        std::printf("{\"particles_target\":%g,\"error\":%s}\n", target,
                    nlohmann::json(e.what()).dump().c_str());
      return 1;
    }
    const nlohmann::json& s = run.summary;
    nlohmann::json j;
    j["packing"] = packing;
    j["particles"] = s["particles"];
    j["bonds"] = s["bonds"];
    j["cn"] = s["CN"];
    j["dofs"] = s["dofs"];
    j["ranks"] = mpi_world_size();
    j["solver"] = solver;
    j["ordering"] = s["ordering"];
    j["petsc_options"] = petsc_options;
    j["seconds"] = s["seconds"];
    j["residual"] = s["residual"];
    j["force_residual"] = s["force_residual"];
    if (solver == "petsc") {
      j["iterations"] = s["iterations"];
    } else {
      j["nnz_L"] = s["factor_nnz"];
      j["factor_gflops"] = s["factor_flops"].get<double>() / 1e9;
    }
    j["nu_fit"] = s["nu_fit"];
    const char* tun = std::getenv("GLIBC_TUNABLES");
    j["huge_pages"] = tun && std::strstr(tun, "glibc.malloc.hugetlb=1") != nullptr;
    j["peak_rss_gb_per_rank"] = mpi_allgather(peak_rss_gb());
    if (is_output_rank()) {
      std::printf("%s\n", j.dump().c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
