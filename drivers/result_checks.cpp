#include "drivers/result_checks.hpp"

#include <cmath>
#include <sstream>

#include "drivers/UcsTest.hpp"
#include "explicit/ExplicitSolver.hpp"
#include "io/CaseFile.hpp"

namespace bdem {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Depth-first over the JSON tree; `first` keeps the first non-finite number's path.
void scan(const nlohmann::json& j, const std::string& path, std::string& first, double& value,
          std::size_t& count) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items())
      scan(v, path.empty() ? k : path + "." + k, first, value, count);
  } else if (j.is_array()) {
    for (std::size_t k = 0; k < j.size(); ++k)
      scan(j[k], path + "[" + std::to_string(k) + "]", first, value, count);
  } else if (j.is_number_float() && !std::isfinite(j.get<double>())) {
    if (count++ == 0) first = path, value = j.get<double>();
  }
}

} // namespace

void require_finite(const nlohmann::json& result) {
  std::string first;
  double value = 0;
  std::size_t count = 0;
  scan(result, "", first, value, count);
  if (count == 0) return;
  throw ResultError("the result is not finite: " + first + " = " + number(value) +
                    (count > 1 ? " (and " + std::to_string(count - 1) + " more non-finite values)"
                               : std::string()) +
                    "; nothing was written as a result");
}

void check_compression(const UcsMeasures& u, bool wall_load_only) {
  const std::pair<const char*, double> readings[] = {{"top-wall force", u.force},
                                                     {"E (Eq. 30)", u.E},
                                                     {"nu (Eq. 29)", u.nu},
                                                     {"E_internal (C-D)", u.E_internal},
                                                     {"E_fit", u.E_fit},
                                                     {"nu_fit", u.nu_fit},
                                                     {"E' (Eq. 32)", u.E_plane_strain},
                                                     {"nu' (Eq. 31)", u.nu_plane_strain}};
  for (const auto& [name, v] : readings)
    if (!std::isfinite(v))
      throw ResultError(std::string("the reading ") + name + " = " + number(v) +
                        " is not finite; nothing was written as a result");
  // F U = u^T K u > 0: a specimen the wall presses pushes back. Zero (or less) means the answer
  // lost every digit (e.g. a wall spring so stiff that K u - f cancels to nothing).
  if (wall_load_only && (!(u.force > 0) || !(u.E > 0)))
    throw ResultError("the top wall pressed the specimen but the readings say top-wall "
                      "force = " +
                      number(u.force) + " N/m and E = " + number(u.E) +
                      " Pa (both must be > 0): the solution lost its digits (compare walls.kn "
                      "with bonds.kn); nothing was written as a result");
}

double residual_bound(const LinearSolver& solver) {
  // An iterative backend has held its answer to the tolerance asked of it (PETSc: bdem's true
  // residual against -ksp_rtol / -ksp_atol, SolveFailed otherwise); here it must be finite.
  return solver.name() == "cholmod" ? direct_residual_bound : INFINITY;
}

void check_static_solve(const StaticResult& r, double bound) {
  if (!(r.residual <= bound))
    throw ResultError("the static solve's residual ||K u - f|| / ||f|| = " + number(r.residual) +
                      " exceeds its bound " + number(bound) + "; nothing was written as a result");
  if (!std::isfinite(r.force_residual))
    throw ResultError("the net forces of the solved state are not finite (" +
                      number(r.force_residual) + "); nothing was written as a result");
}

long steps_needed(double duration, double dt, const std::string& where, const std::string& keys) {
  const double n = std::ceil(duration / dt);
  constexpr double most = 9007199254740992.0; // 2^53
  if (!(n >= 0) || !(n < most))
    throw CaseError(where + ": the run needs " + number(duration) + " s / dt " + number(dt) +
                    " s = " + number(n) + " steps, which no run can take (set by " + keys + ")");
  return static_cast<long>(n);
}

void check_wall_step(double speed, double dt, double rmin, const std::string& where,
                     const std::string& key) {
  const double step = speed * dt, most = wall_step_fraction * rmin;
  if (step <= most) return;
  throw CaseError(where + ": " + key + " = " + number(speed) + " m/s moves the wall " +
                  number(step) + " m per time step of " + number(dt) + " s, more than " +
                  number(most) + " m (" + number(100 * wall_step_fraction) +
                  "% of the smallest disk radius, " + number(rmin) +
                  " m): the wall would pass through the disks it should push; at most " +
                  number(most / dt) + " m/s");
}

double smallest_radius(const Particles& p) {
  double r = INFINITY;
  for (double v : p.radius)
    r = std::min(r, v);
  return r;
}

void check_explicit_state(const ExplicitSolver& s) {
  if (s.steps() <= 0)
    throw ResultError("the explicit run took no step; nothing was written as a result");
  const auto finite = [](const std::vector<double>& v) {
    for (double x : v)
      if (!std::isfinite(x)) return false;
    return true;
  };
  if (!finite(s.displacement()) || !finite(s.velocity()))
    throw ResultError("the explicit run blew up: non-finite displacements or "
                      "velocities at step " +
                      std::to_string(s.steps()) + "; nothing was written as a result");
  const EnergyBalance e = s.energy();
  const std::pair<const char*, double> books[] = {{"kinetic", e.kinetic},  {"elastic", e.elastic},
                                                  {"wall work", e.work},   {"gravity", e.gravity},
                                                  {"damping", e.damping},  {"friction", e.friction},
                                                  {"breakage", e.breakage}};
  for (const auto& [name, v] : books)
    if (!std::isfinite(v))
      throw ResultError(std::string("the explicit run's ") + name + " energy is " + number(v) +
                        " at step " + std::to_string(s.steps()) +
                        "; nothing was written as a result");
}

} // namespace bdem
