// Random packing generator speed and quality. Prints one JSON line per size: disks, wall seconds
// of RandomPacking::build(), and packing_quality's fraction, mean/max overlap (relative to the mean
// radius) and fabric anisotropy. The box is square, sized so the default radii (mean diameter
// 15.83 m) at the default fraction 0.825 give about the requested number of disks.
//   build/release/bench/bench_packing [--sizes 1e4,1e5,1e6] [--seed 1] [--threads 2]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <omp.h>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/process.hpp"
#include "bench/bench_args.hpp"
#include "model/RandomPacking.hpp"

using namespace bdem;
using Clock = std::chrono::steady_clock;

using bench::number_list;

int main(int argc, char** argv) {
  use_huge_pages(argv);
  std::vector<double> sizes = {1e4, 1e5, 1e6};
  std::uint64_t seed = 1;
  int threads = omp_get_max_threads();
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--sizes") && a + 1 < argc)
      sizes = number_list(argv[++a]);
    else if (!std::strcmp(argv[a], "--seed") && a + 1 < argc)
      seed = std::stoull(argv[++a]);
    else if (!std::strcmp(argv[a], "--threads") && a + 1 < argc)
      threads = std::stoi(argv[++a]);
    else {
      std::fprintf(stderr, "usage: %s [--sizes 1e4,1e5,1e6] [--seed 1] [--threads N]\n", argv[0]);
      return 2;
    }
  }
  omp_set_num_threads(threads);
  for (double target : sizes) {
    RandomPacking r;
    r.seed = seed;
    const double mean_r2 = (r.rmin * r.rmin + r.rmin * r.rmax + r.rmax * r.rmax) / 3;
    r.width = r.height = std::sqrt(target * std::numbers::pi * mean_r2 / r.fraction);
    const auto t0 = Clock::now();
    const Particles p = r.build();
    const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
    const PackingQuality q = packing_quality(p, r.width, r.height);
    nlohmann::json j;
    j["disks"] = p.size();
    j["box"] = r.width;
    j["threads"] = threads;
    j["seconds"] = sec;
    j["fraction"] = q.fraction;
    j["mean_overlap"] = q.mean_overlap;
    j["max_overlap"] = q.max_overlap;
    j["fabric_anisotropy"] = q.fabric_anisotropy;
    j["contacts"] = q.contacts;
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
  }
  return 0;
}
