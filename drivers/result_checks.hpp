#pragma once
// The last word on a result before any command calls it a success: exit 0 must mean a checked
// answer. Every driver runs these on what it is about to report and write; a result that fails is
// a ResultError (exit 3, the model could not be solved to an answer) naming the quantity, and
// nothing is written or printed as if it had succeeded.
#include <nlohmann/json.hpp>
#include <string>

#include "model/Particles.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {

struct UcsMeasures;
class ExplicitSolver;

/// A result that failed its final checks (a ModelError: exit 3).
struct ResultError : ModelError {
  using ModelError::ModelError;
};

/// Every number of a result (summary.json and the like) is finite: JSON has no NaN or infinity,
/// and a reading that overflowed is no reading. Throws ResultError naming the first one that is
/// not (its dotted path and value) and how many there are.
void require_finite(const nlohmann::json& result);

/// A compression test's readings: every one finite, and, when the wall is the only load, a
/// specimen pressed by it pushes back (force > 0; the wall's work F U is u^T K u > 0 for any
/// stiffness that holds the specimen) and so has E > 0. Under gravity the top wall may hold the
/// weight (a pull) and the signs prove nothing.
void check_compression(const UcsMeasures& u, bool wall_load_only);

/// The static solve: a finite residual ||K u - f|| / ||f|| within `bound`, and a finite net-force
/// check. Documented in docs/case-files.md (exit statuses).
void check_static_solve(const StaticResult& r, double bound);
/// The residual bound of a direct solve: CHOLMOD reaches about 1e-15 on well-posed models; a
/// larger residual means the factor lost the answer to ill-conditioning.
inline constexpr double direct_residual_bound = 1e-9;
/// The bound a backend's answers are held to here: direct_residual_bound for CHOLMOD; an
/// iterative backend checks its own requested tolerance itself (infinity: finite is enough).
double residual_bound(const LinearSolver& solver);

/// The steps an explicit run needs to cover `duration` at time step `dt`, as a count: refused
/// (CaseError naming the case file `where` and `keys`) when that is not a finite number a run
/// can take (below 2^53, so the count and its double agree).
long steps_needed(double duration, double dt, const std::string& where, const std::string& keys);

/// A wall driven at `speed` moves `speed * dt` per step; past `max_fraction` of the smallest
/// disk radius it jumps through the disks it should push (their contacts are found between steps)
/// and the run means nothing. Refused (CaseError naming the case file `where` and `key`) with the
/// bound.
void check_wall_step(double speed, double dt, double rmin, const std::string& where,
                     const std::string& key);
inline constexpr double wall_step_fraction = 0.05;
double smallest_radius(const Particles& p);

/// The end state of an explicit run: steps taken, finite displacements, velocities and energy
/// books (a run that blew up is no answer, whatever stopped it).
void check_explicit_state(const ExplicitSolver& s);

} // namespace bdem
