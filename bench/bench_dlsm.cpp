// The explicit DLSM's force update (interactions/dlsm_dynamics: the four passes of a step, local
// strains to particle forces) on Cubic-II blocks of about 1e4, 1e5, 1e6 particles: bond updates
// per second (bonds x updates / wall second) at 1 and 2 threads, and what building it costs.
// Prints one JSON line a size. The particle pass of the leapfrog is not in it (the 2D figures of
// bench_explicit include theirs: about a third of a step there).
//   build/release/bench/bench_dlsm [--sizes 1e4,1e5,1e6]
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "bench/bench_args.hpp"
#include "interactions/dlsm_dynamics.hpp"
#include "model/CubicPacking.hpp"

using namespace bdem;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
} // namespace

int main(int argc, char** argv) {
  std::vector<double> sizes = {1e4, 1e5, 1e6};
  const int max_threads = omp_get_max_threads();
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--sizes") && a + 1 < argc) {
      sizes = bench::number_list(argv[++a]);
    } else {
      std::fprintf(stderr, "usage: %s [--sizes 1e4,1e5,1e6]\n", argv[0]);
      return 2;
    }
  }
  for (double target : sizes) {
    const int n = static_cast<int>(std::lround(std::cbrt(target)));
    auto t0 = Clock::now();
    CubicPacking c;
    c.nx = c.ny = c.nz = n;
    Model m;
    m.particles = c.build();
    m.bonds = c.bonds();
    m.law.name = "dlsm";
    m.law.kn = 1e9, m.law.ks = 0.2e9, m.law.dwr = 0;
    m.layout = DofLayout::point3d();
    nlohmann::json j;
    j["particles"] = m.particles.size();
    j["bonds"] = m.bonds.size();
    j["seconds"]["packing"] = since(t0);
    t0 = Clock::now();
    DlsmDynamics d(m);
    j["seconds"]["build"] = since(t0);
    const std::size_t N = m.particles.size();
    std::vector<double> u[3];
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> U(-1e-4, 1e-4);
    for (auto& v : u) {
      v.resize(N);
      for (double& x : v)
        x = U(rng);
    }
    MotionState s;
    s.n = N, s.components = 3;
    for (int k = 0; k < 3; ++k)
      s.u[k] = s.v[k] = u[k].data();
    const long updates = std::max(5L, static_cast<long>(3e7 / static_cast<double>(m.bonds.size())));
    for (int threads : {1, 2}) {
      if (threads > max_threads) continue;
      omp_set_num_threads(threads);
      d.update(s, 1.0); // first touch
      t0 = Clock::now();
      for (long k = 0; k < updates; ++k)
        d.update(s, 1.0);
      const double sec = since(t0);
      j["bond_updates_per_second"][std::to_string(threads) + "_threads"] =
          static_cast<double>(m.bonds.size()) * static_cast<double>(updates) / sec;
    }
    j["updates_timed"] = updates;
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
  }
  return 0;
}
