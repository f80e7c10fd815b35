// The particle pass deals each thread its own share of the particles and works through it in
// blocks; the share must be the one `omp for schedule(static)` gives, so its per-thread sums (the
// kinetic energy, the damping's work) add in the order a plain loop of that schedule adds them.
#include <gtest/gtest.h>

#include <omp.h>

#include <vector>

#include "parallel/ThreadPartials.hpp"

using namespace bdem;

TEST(StaticShare, IsTheShareOmpForScheduleStaticGives) {
  for (const int threads : {1, 2, 3, 4, 7})
    for (const long n : {0L, 1L, 5L, 6L, 7L, 100L, 4097L}) {
      std::vector<int> owner(static_cast<std::size_t>(n), -1);
      int team = 0; // the runtime may give fewer threads than asked for
#pragma omp parallel num_threads(threads)
      {
#pragma omp single
        team = omp_get_num_threads();
#pragma omp for schedule(static)
        for (long k = 0; k < n; ++k)
          owner[static_cast<std::size_t>(k)] = omp_get_thread_num();
      }
      std::vector<int> dealt(static_cast<std::size_t>(n), -1);
      for (int t = 0; t < team; ++t) {
        const StaticShare s(static_cast<std::size_t>(n), t, team);
        ASSERT_LE(s.begin, s.end);
        for (std::size_t k = s.begin; k < s.end; ++k) {
          EXPECT_EQ(dealt[k], -1) << "iteration " << k << " dealt twice";
          dealt[k] = t;
        }
      }
      EXPECT_EQ(dealt, owner) << n << " iterations, " << team << " threads";
    }
}
