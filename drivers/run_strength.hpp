#pragma once
// `bdem explicit` of a strength test (test.type = "ucs_failure" or "brazilian",
// drivers/StrengthTest.hpp): the top platen moves down at test.velocity until the stress has fallen
// below test.post_peak of its peak after bonds broke, or the travel reaches test.max_strain of the
// specimen's height; the stress-strain curve and broken bonds over strain go to history.csv, the
// peak strength and what breakage left to summary.json. And `bdem strength`: both tests of one
// material and the ratio of their strengths.
#include "drivers/run_explicit.hpp"

namespace bdem {

struct StrengthRun {
  Model model;
  std::vector<double> u;         ///< 3n at the end
  std::vector<BondBreak> broken; ///< per bond, at the end
  long steps = 0;
  double dt = 0, seconds = 0;
  double peak_stress = 0; ///< Pa
  nlohmann::json summary;
};

StrengthRun run_strength_case(const CaseConfig& c, const ExplicitRunOptions& o);

/// The strength test's specimen: the packing, cut to a disk for the Brazilian test before the
/// bonds are formed (so the bond gap a contact number target asks for is the disk's own), its
/// bonds and law; the seconds spent on the packing and the bonds.
Model build_strength_specimen(const CaseConfig& c, double& t_packing, double& t_bonds);

/// The case as a UCS to failure and as a Brazilian test (test.type set to each, the rest as
/// given; the Brazilian disk cut from the same packing box), into o.out_dir/ucs_failure and
/// o.out_dir/brazilian, and o.out_dir/summary.json with both strengths and their ratio, all
/// committed together. When a specimen did not fail (explicit.max_steps came first, or no bond
/// broke by test.max_strain) there is no ratio: the summary says `"complete": false` and why
/// (`incomplete`), and everything goes to o.out_dir/partial instead.
nlohmann::json run_strength_pair(const CaseConfig& c, const ExplicitRunOptions& o);

} // namespace bdem
