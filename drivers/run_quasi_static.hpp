#pragma once
// The strength tests (ucs_failure, brazilian) with test.method = "quasi_static", run by
// `bdem static` (and `bdem strength`): the specimen of the explicit test, its platens as the
// static UCS's frictionless wall springs on the disks that touch them at the start, broken event
// by event on the implicit solver (statics/SequentiallyLinear.hpp) until the stress falls below
// test.post_peak of its peak. One history.csv row per event, frames with the broken bonds,
// summary.json with the `strength` block of the explicit tests (docs/breakage.md).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "drivers/StrengthTest.hpp"
#include "drivers/run_explicit.hpp"
#include "statics/SequentiallyLinear.hpp"

namespace bdem {

/// The specimen as the quasi-static run solves it: the explicit test's specimen and geometry,
/// the platens as frictionless wall springs (walls.kn) on the disks within 1e-6 of the smallest
/// radius of them at the start (and within the jaws' reach), the top platen displaced down by
/// 1 m (the unit load); the bottom platen's disk nearest the middle pinned in x (the platens
/// leave that translation free) and, in the Brazilian test, in rotation too (its two loaded disks
/// may stand on one vertical, about which the round specimen would turn freely).
struct QuasiStaticSpecimen {
  Model model;
  StrengthGeometry geometry;
  DofMap dofs{0, true};
  int pin = -1;
  double packing_seconds = 0, bonds_seconds = 0;
};
/// Checks the case (as run_quasi_static_case) and builds it.
void prepare_quasi_static(const CaseConfig& c, QuasiStaticSpecimen& s);

/// One event: the platens' travel and the stress at which its bonds broke, the stress the
/// damaged network carries at that travel afterwards, and the bonds.
struct QuasiStaticEvent {
  double travel = 0, stress = 0, force = 0, stress_after = 0;
  std::vector<std::size_t> bonds;
};

struct QuasiStaticRun {
  Model model;
  std::vector<QuasiStaticEvent> events;
  std::vector<BondBreak> broken; ///< per bond, at the end
  double peak_stress = 0;        ///< Pa
  double modulus = 0;            ///< the intact specimen's stress over strain (Pa)
  double E50 = 0;
  std::string stopped_by;
  nlohmann::json summary;
};

/// The run; o.out_dir, o.every (a frame every that many events besides the first and last),
/// o.outputs and o.output_prefix as for the explicit strength tests. Refuses (CaseError) other
/// tests, solvers other than CHOLMOD, gravity, 3D models and bonds that cannot break, and a
/// specimen in which no bond ever breaks.
QuasiStaticRun run_quasi_static_case(const CaseConfig& c, const ExplicitRunOptions& o,
                                     const SequentiallyLinearOptions& so = {});

} // namespace bdem
