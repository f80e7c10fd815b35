#pragma once
// `explicit.start = "static"`: the static equilibrium an explicit run with segment walls begins
// from, so that switching on its loads (gravity) at time 0 sends no wave through the model.
// The implicit solver takes the segment walls where they are at time 0 as normal springs on the
// disks touching them (pressed by their overlaps there; no shear, as the explicit walls' contacts
// begin without shear history); contacts that come out pulling are dropped and disks that come
// to press a wall are added, until none changes (the walls push only); rigid motions nothing
// holds (a specimen on a frictionless platen slides freely) get zero amplitude.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/CaseFile.hpp"
#include "model/Model.hpp"

namespace bdem {

struct StaticStart {
  std::vector<double> u;         ///< 3n
  std::vector<BondForce> forces; ///< per bond
  std::size_t wall_contacts = 0; ///< disks pressing a wall in the end
  int rounds = 0;                ///< solves until the pressing set stayed
  std::size_t overstressed = 0;  ///< bonds the static state already loads past their strength
  double force_residual = 0;     ///< the solve's check (StaticResult::force_residual)
  double seconds = 0;
};

/// The equilibrium of m (its bonds, gravity and m.segments at time 0) by the case's solver.
/// Throws ModelError when the walls do not hold the model.
StaticStart static_start(const CaseConfig& c, const Model& m);

class ExplicitSolver;
/// explicit.start as the case says, on a solver about to take its first step: "static" finds
/// the equilibrium and starts s from it (nothing on a resumed run, whose checkpoint holds the
/// state). Returns summary.json's `start`.
nlohmann::json begin_run(const CaseConfig& c, const Model& m, ExplicitSolver& s, bool resumed);

} // namespace bdem
