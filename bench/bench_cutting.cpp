// Contacts' cost in the rock-cutting case: a random block of about N disks (radii 2-4 m, 2:1,
// CN 5, ks/kn = 0.2, the shipped cutting case's strengths) cut by the cutter for a fixed number
// of steps (timed once the cutter's tip is 10 m into the block), against the same block's
// pure-bond run (no strengths, no contacts, no walls) over the same steps.
// Prints one JSON line per size: bond + contact updates per second of each run on the threads
// OpenMP has, their ratio, and the shares of the cutting run's time (bonds, particle pass,
// contact forces, contact detection).
//   build/release/bench/bench_cutting [--sizes 5e4,1e5] [--steps 3000]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <omp.h>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/process.hpp"
#include "bench/bench_args.hpp"
#include "drivers/CuttingTest.hpp"
#include "drivers/run_case.hpp"
#include "explicit/ExplicitSolver.hpp"

using namespace bdem;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  use_huge_pages(argv);
  std::vector<double> sizes = {5e4};
  long steps = 3000;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--sizes") && a + 1 < argc)
      sizes = bench::number_list(argv[++a]);
    else if (!std::strcmp(argv[a], "--steps") && a + 1 < argc)
      steps = std::atol(argv[++a]);
    else {
      std::fprintf(stderr, "usage: %s [--sizes 5e4,1e5] [--steps 3000]\n", argv[0]);
      return 2;
    }
  }
  for (double target : sizes) {
    // A 2:1 block holding about `target` disks at solid fraction 0.825, mean r^2 = 9.33 m^2.
    const double area = target * std::acos(-1.0) * 9.333 / 0.825, H = std::sqrt(area / 2);
    const std::vector<std::string> sets = {"packing.type=random",
                                           "packing.width=" + std::to_string(2 * H),
                                           "packing.height=" + std::to_string(H),
                                           "packing.rmin=2.0",
                                           "packing.rmax=4.0",
                                           "bonds.target_cn=5.0",
                                           "bonds.ks_ratio=0.2",
                                           "bonds.dwr=0.5",
                                           "bonds.tensile_strength=2e6",
                                           "bonds.cohesion=4e6",
                                           "bonds.friction_angle=30",
                                           "test.type=cutting",
                                           "test.cut_depth=30.0",
                                           "explicit.damping=0.1",
                                           "explicit.safety=0.25"};
    const CaseConfig c = parse_case("", "bench_cutting.toml", sets);
    double t_packing = 0, t_bonds = 0;
    Model m = build_network(c, nullptr, t_packing, t_bonds);
    nlohmann::json j;
    j["particles"] = m.particles.size();
    j["bonds"] = m.bonds.size();
    j["steps"] = steps;
    j["threads"] = omp_get_max_threads();
    const CuttingGeometry g = cutting_geometry(c, m.particles);
    auto run = [&](const Model& model, const ExplicitParams& p, nlohmann::json& out) {
      ExplicitSolver s(model, DofMap(model.particles.size(), true), p);
      // Timed once the cutter is 10 m into the block, where contacts and breakage work.
      const long warmup = static_cast<long>((g.block.xmin + 10 - g.tip_x) / g.speed / s.dt());
      for (long k = 0; k < warmup; ++k)
        s.step();
      const ExplicitTimings before = s.timings();
      double updates = 0;
      const auto t0 = Clock::now();
      for (long k = 0; k < steps; ++k) {
        s.step();
        updates += static_cast<double>(model.bonds.size() - s.broken_count()) +
                   static_cast<double>(s.contacts() ? s.contacts()->candidates() : 0);
      }
      const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
      ExplicitTimings t = s.timings();
      t.bonds -= before.bonds, t.particles -= before.particles;
      t.contacts -= before.contacts, t.detection -= before.detection;
      out = {{"seconds", sec},
             {"warmup_steps", warmup},
             {"updates_per_second", updates / sec},
             {"broken_bonds", s.broken_count()},
             {"contact_pairs", s.contacts() ? s.contacts()->candidates() : 0},
             {"contact_rebuilds", s.contacts() ? s.contacts()->rebuilds() : 0},
             {"share",
              {{"bonds", t.bonds / sec},
               {"particles", t.particles / sec},
               {"contact_forces", t.contacts / sec},
               {"contact_detection", t.detection / sec}}}};
    };
    // The cutting run: walls, cutter, strengths, contacts.
    Model cut = m;
    cut.segments = cutting_walls(c, g);
    ExplicitParams pc;
    pc.damping = 0.1;
    pc.safety = 0.25;
    pc.contacts = ContactParams{c.bonds.kn, 0.2 * c.bonds.kn, c.contacts.friction};
    run(cut, pc, j["cutting"]);
    // The pure-bond run: the same bonds, unbreakable, nothing else.
    Model pure = m;
    pure.law.tensile_strength = pure.law.cohesion = INFINITY;
    ExplicitParams pp;
    pp.damping = 0.1;
    pp.safety = 0.25;
    run(pure, pp, j["pure_bonds"]);
    j["throughput_ratio"] = j["pure_bonds"]["updates_per_second"].get<double>() /
                            j["cutting"]["updates_per_second"].get<double>();
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
  }
}
