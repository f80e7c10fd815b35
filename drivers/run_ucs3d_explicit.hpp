#pragma once
// The UCS of a 3D model run by the explicit damped solver (`bdem explicit`, `bdem resume`): the
// lattice, platens and pins of the static run (drivers/run_ucs3d), the top platen moving at
// test.velocity until test.displacement, then held, to rest (explicit.tolerance) or
// explicit.max_steps; the same readings in summary.json, and the 2D explicit run's outputs
// (drivers/ExplicitOutputs: result.h5 frames in 3D, history.csv, checkpoints). A run whose
// kinetic energy and damping outgrow the energy the platens put in (an unstable block, ks/kn
// below its limit) stops with a ModelError naming the cause. And the cross-check of that run
// against the static solve (`bdem crosscheck`).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "drivers/Ucs3dTest.hpp"
#include "drivers/run_explicit.hpp"
#include "io/CaseFile.hpp"

namespace bdem {

struct Ucs3dExplicitRun {
  std::vector<double> u; ///< ux, uy, uz per particle at the end
  Ucs3dMeasures measures;
  long steps = 0;
  bool converged = false; ///< reached explicit.tolerance (else stopped by max_steps)
  double seconds = 0;
  nlohmann::json summary;
};

Ucs3dExplicitRun run_ucs3d_explicit(const CaseConfig& c, const ExplicitRunOptions& o);
/// What `bdem explicit` prints of that summary (`resumed`: " resumed at step N" or empty).
std::string ucs3d_explicit_report(const CaseConfig& c, const nlohmann::json& summary,
                                  const std::string& resumed);

/// Both solves of the case and their agreement (nu and E of Eq. 29-30, the translations' relative
/// L2); summary.json is the static one with a `crosscheck` section, written as run_crosscheck
/// writes it.
struct Crosscheck3d {
  bool agrees = false;
  nlohmann::json summary;
};
Crosscheck3d run_ucs3d_crosscheck(const CaseConfig& c, const ExplicitRunOptions& o,
                                  const CrosscheckTolerance& tol = {});

} // namespace bdem
