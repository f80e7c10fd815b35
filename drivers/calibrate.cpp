#include "drivers/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "drivers/build_model.hpp"
#include "drivers/loading/LoadingTest.hpp"
#include "drivers/run_case.hpp"
#include "parallel/petsc_runtime.hpp"

namespace bdem {
namespace {

struct Reading {
  double nu = 0, E = 0; // plane-stress readings the target is compared with
  double alpha = 0;     // sum of l^2 over the specimen area
  double CN = 0;
};

class Evaluator {
public:
  Evaluator(const CalibrationTarget& t, CalibrationResult& out) : t_(t), out_(out) {
    // A calibration solves its specimen again and again (a value search: 10 and more solves),
    // which solver.type = "auto" weighs.
    session_.solves = 10;
  }

  Reading operator()(const CaseConfig& c) {
    const StaticRun run = run_static_case(c, "", &session_);
    const auto& s = run.summary;
    Reading r;
    r.nu = s[t_.poisson == "fit" ? "nu_fit" : "nu"].get<double>();
    r.E = s[t_.modulus == "fit"        ? "E_fit"
            : t_.modulus == "internal" ? "E_internal"
                                       : "E"]
              .get<double>();
    // Over the bonds this rank writes (all, or a part's bonds whose i it owns), then all ranks.
    const Model& m = run.model;
    double l2 = 0;
    for (std::size_t b = 0; b < m.bonds.size(); ++b)
      if (static_cast<std::size_t>(m.bonds.i[b]) < m.owned())
        l2 += m.bonds.length[b] * m.bonds.length[b];
    if (m.part.active()) mpi_sum(&l2, 1);
    r.alpha = l2 / (s["width"].get<double>() * s["height"].get<double>());
    r.CN = s["CN"].get<double>();
    ++out_.solves;
    out_.log.push_back({{"ks_ratio", c.bonds.ks_ratio},
                        {"kn", c.bonds.kn},
                        {"CN", r.CN},
                        {"target_cn", c.bonds.target_cn ? *c.bonds.target_cn : r.CN},
                        {"nu", r.nu},
                        {"E", r.E}});
    return r;
  }

  double prep_seconds() const { return session_.geometry.seconds; }

private:
  const CalibrationTarget& t_;
  CalibrationResult& out_;
  StaticSession session_;
};

} // namespace

CalibrationResult calibrate(const CaseConfig& c0, const CalibrationTarget& t) {
  const auto t0 = Clock::now();
  test_for(c0, Command::calibrate);
  if (case_dimension(c0) == 3) return calibrate_dlsm(c0, t);
  if (!(t.E > 0) || !std::isfinite(t.E))
    throw CaseError("calibrate: --E must be a positive modulus (Pa)");
  if (!(t.nu > -1 && t.nu < (t.plane_strain ? 0.5 : 1.0)))
    throw CaseError(std::string("calibrate: --nu must lie in (-1, ") +
                    (t.plane_strain ? "0.5) in plane strain" : "1) in plane stress (2D)"));
  if (t.modulus != "eq30" && t.modulus != "internal" && t.modulus != "fit")
    throw CaseError("calibrate: --modulus must be eq30, internal or fit");
  if (t.poisson != "eq29" && t.poisson != "fit")
    throw CaseError("calibrate: --poisson must be eq29 or fit");
  // Plane-strain targets through Eq. 31-32: nu = nu'/(1 - nu'), E = E' (1 + nu)^2/(1 + 2 nu).
  const double nu_t = t.plane_strain ? t.nu / (1 - t.nu) : t.nu;
  const double E_t = t.plane_strain ? t.E * (1 + nu_t) * (1 + nu_t) / (1 + 2 * nu_t) : t.E;

  CalibrationResult out;
  Evaluator eval(t, out);
  CaseConfig c = c0;
  // Every way out records the case reached and the time spent.
  auto finish = [&]() -> CalibrationResult& {
    out.calibrated = c;
    out.seconds = since(t0);
    out.geometry_seconds = eval.prep_seconds();
    return out;
  };
  // Solves nu(r) = nu_t for r = ks/kn in [0, max] at c's geometry; nu falls as r grows.
  // Returns false (r at the bound) when the target lies beyond the reachable range.
  Reading last;
  // Central forces alone (ks = 0) can leave floppy particles at low CN: the search's floor is then
  // ks/kn = 1e-4, whose shear springs hold them while adding next to nothing to the stiffness.
  double r_min = 0;
  auto eval_at = [&](CaseConfig& cc, double r) {
    cc.bonds.ks_ratio = std::max(r, r_min);
    try {
      return eval(cc);
    } catch (const ModelError&) {
      if (cc.bonds.ks_ratio != 0) throw;
      r_min = 1e-4;
      cc.bonds.ks_ratio = r_min;
      return eval(cc);
    }
  };
  // `known`: the reading at r_start is already in hand (the solve is not repeated).
  // nu(r) is steep near r = 0 (soft networks) and flat at large r, so the root is sought in
  // u = ln(r + 1e-3), where it is close to linear over the whole range: secant steps, kept inside
  // the bracket once both sides are seen (regula falsi).
  auto to_u = [](double r) { return std::log(r + 1e-3); };
  auto to_r = [](double u) { return std::exp(u) - 1e-3; };
  auto solve_ratio = [&](double r_start, bool known = false) {
    double lo = 0, hi = 0, f_lo = 0, f_hi = 0; // in u: nu(lo) > target > nu(hi), once seen
    bool have_lo = false, have_hi = false;
    double r = std::clamp(r_start, 0.0, t.max_ks_ratio);
    double u_prev = 0, f_prev = 0;
    bool have_prev = false;
    for (int it = 0; it < 40; ++it) {
      if (!(known && it == 0)) last = eval_at(c, r);
      r = c.bonds.ks_ratio;
      const double u = to_u(r), f = last.nu - nu_t;
      if (std::abs(f) <= 0.25 * t.nu_tolerance) return true;
      if (f < 0 && r <= r_min) return false; // nu at the floor is the most this geometry gives
      if (f > 0 && r >= t.max_ks_ratio) return false;
      if (f > 0)
        lo = u, f_lo = f, have_lo = true; // nu too high: more shear stiffness
      else
        hi = u, f_hi = f, have_hi = true;
      double next;
      if (have_prev && f != f_prev) {
        next = u - f * (u - u_prev) / (f - f_prev);
      } else { // the affine slope, dnu/du = -4 (r + 1e-3)/(3 + r)^2
        next = u + f * (3 + r) * (3 + r) / (4 * (r + 1e-3));
      }
      if (have_lo && have_hi && !(next > lo && next < hi))
        next = lo - f_lo * (hi - lo) / (f_hi - f_lo);
      u_prev = u;
      f_prev = f;
      have_prev = true;
      r = std::clamp(to_r(next), r_min, t.max_ks_ratio);
    }
    return std::abs(last.nu - nu_t) <= t.nu_tolerance;
  };

  const double r_affine = (1 - 3 * nu_t) / (1 + nu_t);
  out.affine_ks_ratio = r_affine;
  bool ok = solve_ratio(r_affine);
  out.affine_kn = 2 * E_t / (last.alpha * (1 - nu_t));
  if (!ok && last.nu < nu_t && c.bonds.ks_ratio <= r_min) {
    // The paper's geometric factor: fewer bonds per particle raise nu at ks = 0. Search CN
    // downward in steps of 0.25 for a network that reaches the target.
    const double cn_here = last.CN;
    double best_nu = last.nu, best_cn = cn_here;
    bool found = false;
    Reading at_found;
    double last_cn = cn_here;
    for (double cn = std::floor(cn_here * 4 - 1e-9) / 4; cn >= 3.5; cn -= 0.25) {
      CaseConfig trial = c;
      trial.bonds.gap.reset();
      trial.bonds.target_cn = cn;
      Reading at;
      try {
        at = eval_at(trial, 0);
      } catch (const std::exception&) {
        break; // nothing solvable below: the network has fallen apart
      }
      if (at.CN > last_cn - 1e-9) continue; // a lattice's shells go whole: no thinner network
      last_cn = at.CN;
      if (at.nu > best_nu) best_nu = at.nu, best_cn = at.CN;
      if (at.nu >= nu_t) {
        c = trial;
        at_found = at;
        found = true;
        break;
      }
    }
    if (!found) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "nu = %.4g is unreachable for this packing: the largest reached is nu = "
                    "%.4g (ks/kn = %.2g, CN %.3f), and no lower CN this packing allows (down to "
                    "3.5, or until the network falls apart) reaches it",
                    nu_t, best_nu, r_min, best_cn);
      out.message = buf;
      return finish();
    }
    last = at_found;
    ok = solve_ratio(c.bonds.ks_ratio, true);
  }
  if (!ok) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "nu = %.4g is unreachable for this packing: ks/kn = %.3g gives nu = %.4g "
                  "(the search stops at ks/kn = %.3g)",
                  nu_t, c.bonds.ks_ratio, last.nu, t.max_ks_ratio);
    out.message = buf;
    return finish();
  }
  // E by Eq. 30 is the bonds' and the wall springs' compliance in series, 1/E = a/kn + b, with
  // b = 0 when the walls scale with kn (walls.kn unset): then one scaling of kn is exact. With
  // fixed walls, two readings give a and b, the next kn follows, and 1/b caps the reachable E.
  std::vector<std::pair<double, double>> pts; // (1/kn, 1/E) at the current ks/kn
  for (int it = 0; it < 12; ++it) {
    if (std::abs(last.E / E_t - 1) <= 0.25 * t.E_tolerance &&
        std::abs(last.nu - nu_t) <= t.nu_tolerance)
      break;
    pts.emplace_back(1 / c.bonds.kn, 1 / last.E);
    double kn = c.bonds.kn * E_t / last.E;
    if (pts.size() >= 2) {
      const auto [x1, y1] = pts[pts.size() - 2];
      const auto [x2, y2] = pts.back();
      const double a = (y2 - y1) / (x2 - x1), b = y2 - a * x2;
      if (a > 0 && 1 / E_t - b <= 0) {
        char buf[400];
        std::snprintf(buf, sizeof buf,
                      "E = %.4g Pa is unreachable by the %s reading: the wall springs "
                      "(walls.kn = %.4g N/m) cap it at about %.4g Pa; raise walls.kn, leave it "
                      "unset (walls scale with kn) or use --modulus internal",
                      E_t, t.modulus.c_str(), c.wall_kn(), 1 / b);
        out.message = buf;
        return finish();
      }
      if (a > 0) kn = a / (1 / E_t - b);
    }
    c.bonds.kn = kn;
    last = eval(c);
    if (std::abs(last.nu - nu_t) > 0.25 * t.nu_tolerance) { // fixed walls: nu moves with kn
      solve_ratio(c.bonds.ks_ratio, true);
      pts.clear();
    }
  }
  out.nu = t.plane_strain ? last.nu / (1 + last.nu) : last.nu;
  out.E = t.plane_strain ? last.E * (1 + 2 * last.nu) / ((1 + last.nu) * (1 + last.nu)) : last.E;
  out.reached =
      std::abs(last.nu - nu_t) <= t.nu_tolerance && std::abs(last.E / E_t - 1) <= t.E_tolerance;
  if (!out.reached) out.message = "the search did not meet the tolerances (see the solves)";
  return finish();
}

} // namespace bdem
