#pragma once
// `bdem explicit` of a cutting case (test.type = "cutting"): the explicit run of the block and
// cutter (drivers/CuttingTest.hpp) until the tip has travelled test.cut_length, with the cutting
// force history, broken bonds over time, the energy books and what breakage left.
#include "drivers/run_explicit.hpp"

namespace bdem {

struct CuttingRun {
  Model model;
  std::vector<double> u; ///< 3n at the end
  long steps = 0;
  double dt = 0, seconds = 0;
  nlohmann::json summary;
};

CuttingRun run_cutting_case(const CaseConfig& c, const ExplicitRunOptions& o);

} // namespace bdem
