// Explicit solver throughput and time to static equilibrium. Prints JSON lines:
//  - for triangle lattices of 1e4, 1e5, 1e6 particles (dGap 0.01 d, ks/kn = 0.2): bond updates per
//    second (bonds x steps / wall second) with 1 and 2 threads;
//  - for T20, T100, T300 UCS: the steps and seconds the explicit solver needs to reach its static
//    tolerance (explicit.tolerance, default 1e-6; --tolerance to change) against the static solve.
//   build/release/bench/bench_explicit [--sizes 1e4,1e5,1e6] [--ucs 20,100,300] [--tolerance 1e-4]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <omp.h>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/process.hpp"
#include "bench/bench_args.hpp"
#include "drivers/run_explicit.hpp"
#include "explicit/ExplicitSolver.hpp"

using namespace bdem;
using Clock = std::chrono::steady_clock;

using bench::number_list;

int main(int argc, char** argv) {
  use_huge_pages(argv);
  std::vector<double> sizes = {1e4, 1e5, 1e6}, ucs = {20, 100, 300};
  std::string tolerance = "1e-6";
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--sizes") && a + 1 < argc)
      sizes = number_list(argv[++a]);
    else if (!std::strcmp(argv[a], "--ucs") && a + 1 < argc)
      ucs = number_list(argv[++a]);
    else if (!std::strcmp(argv[a], "--tolerance") && a + 1 < argc)
      tolerance = argv[++a];
    else {
      std::fprintf(stderr,
                   "usage: %s [--sizes 1e4,1e5,1e6] [--ucs 20,100,300] [--tolerance 1e-6]\n",
                   argv[0]);
      return 2;
    }
  }
  for (double target : sizes) {
    const int N = static_cast<int>(std::lround(std::sqrt(target)));
    const CaseConfig c =
        parse_case("", "bench.toml", {"packing.N=" + std::to_string(N), "bonds.ks_ratio=0.2"});
    const PreparedUcs prep = prepare_ucs(c);
    nlohmann::json j;
    j["particles"] = prep.model.particles.size();
    j["bonds"] = prep.model.bonds.size();
    const int max_threads = omp_get_max_threads();
    for (int threads : {1, 2}) {
      if (threads > max_threads) continue;
      omp_set_num_threads(threads);
      ExplicitSolver s(prep.model, prep.dofs, {});
      s.set_wall_displacement(prep.ucs.top_wall(prep.model), 0, -0.01);
      // Enough steps for about a second of work, at least 10.
      const long steps = std::max(10L, static_cast<long>(5e7 / prep.model.bonds.size()));
      s.step();
      const auto t0 = Clock::now();
      for (long k = 0; k < steps; ++k)
        s.step();
      const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
      j["bond_updates_per_second"][std::to_string(threads) + "_threads"] =
          prep.model.bonds.size() * steps / sec;
      j["steps_timed"] = steps;
    }
    omp_set_num_threads(max_threads);
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
  }
  for (double N : ucs) {
    const CaseConfig c = parse_case("", "bench_ucs.toml",
                                    {"packing.N=" + std::to_string(static_cast<int>(N)),
                                     "bonds.ks_ratio=0.2", "explicit.tolerance=" + tolerance});
    const Crosscheck x = run_crosscheck(c, {});
    nlohmann::json j = x.summary["crosscheck"];
    j["case"] = "T" + std::to_string(static_cast<int>(N));
    j["particles"] = x.static_run.model.particles.size();
    j["explicit_tolerance"] = std::stod(tolerance);
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
  }
  return 0;
}
