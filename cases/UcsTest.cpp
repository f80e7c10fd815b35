#include "cases/UcsTest.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "solvers/petsc_runtime.hpp"

namespace bdem {
namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

// Nearest particle to (x, y); ties (to 1e-9 of the radius) go to the smaller x, then smaller id.
int nearest(const Particles& p, double x, double y, const std::vector<int>* among = nullptr) {
  int best = -1;
  double bd = inf;
  auto consider = [&](int k) {
    const double d = std::hypot(p.x[k] - x, p.y[k] - y);
    const double tol = 1e-9 * p.radius[k];
    if (best < 0 || d < bd - tol || (std::abs(d - bd) <= tol && p.x[k] < p.x[best] - tol)) {
      best = k;
      bd = d;
    }
  };
  if (among)
    for (int k : *among)
      consider(k);
  else
    for (int k = 0; k < static_cast<int>(p.size()); ++k)
      consider(k);
  return best;
}
} // namespace

namespace {
// Least squares of [1, x, y] over the particles [0, n) of p inside the middle `fraction` of b;
// `reduce` adds the sums up over the ranks of a distributed model.
template <class Reduce>
StrainFit fit_in(const Particles& p, std::size_t n, const Bounds& b, const std::vector<double>& u,
                 double fraction, Reduce reduce) {
  const double xc = b.xmin + 0.5 * b.width(), yc = b.ymin + 0.5 * b.height();
  const double hx = 0.5 * fraction * b.width(), hy = 0.5 * fraction * b.height();
  // Normal equations of [1, x, y] for ux and uy, centred for conditioning; 3x3, solved by
  // Cramer's rule: the central part holds hundreds of disks in any specimen worth fitting.
  double sums[16] = {}; // S (9), rx (3), ry (3), count
  double(*S)[3] = reinterpret_cast<double(*)[3]>(sums);
  double *rx = sums + 9, *ry = sums + 12;
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = p.x[k] - xc, dy = p.y[k] - yc;
    if (std::abs(dx) > hx || std::abs(dy) > hy) continue;
    const double phi[3] = {1, dx, dy};
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c)
        S[a][c] += phi[a] * phi[c];
      rx[a] += phi[a] * u[3 * k];
      ry[a] += phi[a] * u[3 * k + 1];
    }
    sums[15] += 1;
  }
  reduce(sums, 16);
  StrainFit f;
  f.particles = static_cast<int>(sums[15]);
  auto det3 = [](const double M[3][3]) {
    return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
           M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
           M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
  };
  const double D = det3(S);
  if (f.particles < 3 || !(std::abs(D) > 1e-12 * S[0][0] * S[1][1] * S[2][2]))
    throw ModelError("UCS: too few particles in the central part to fit the strain");
  // Column c of S replaced by the right-hand side gives coefficient c.
  auto coeff = [&](const double rhs[3], int c) {
    double M[3][3];
    for (int a = 0; a < 3; ++a)
      for (int e = 0; e < 3; ++e)
        M[a][e] = e == c ? rhs[a] : S[a][e];
    return det3(M) / D;
  };
  f.exx = coeff(rx, 1);
  f.exy = coeff(rx, 2);
  f.eyx = coeff(ry, 1);
  f.eyy = coeff(ry, 2);
  return f;
}
} // namespace

StrainFit fit_strain(const Particles& p, const std::vector<double>& u, double fraction) {
  return fit_in(p, p.size(), disk_bounds(p), u, fraction, [](double*, int) {});
}

StrainFit fit_strain(const Model& m, const Bounds& bounds, const std::vector<double>& u,
                     double fraction) {
  if (!m.part.active())
    return fit_in(m.particles, m.particles.size(), bounds, u, fraction, [](double*, int) {});
  return fit_in(m.particles, m.owned(), bounds, u, fraction, mpi_sum);
}

double triangle_measure_row_y(double d, int rows) {
  return d / 2 + (rows / 2) * d * std::sqrt(3.0) / 2;
}

void UcsTest::apply(Model& m) const {
  const Bounds b = disk_bounds(m.particles);
  m.walls.clear();
  Wall bottom{"bottom", 0, 1, b.ymin, kw_, 0, 0};
  Wall top{"top", 0, -1, -b.ymax, kw_, 0, -U_};
  m.walls = {bottom, top};
  double rmin = inf;
  for (double r : m.particles.radius)
    rmin = std::min(rmin, r);
  m.wall_contacts = find_wall_contacts(m.particles, m.walls, 1e-6 * rmin);
}

int UcsTest::pinned_particle(const Model& m) const {
  std::vector<int> bottom;
  for (const auto& c : m.wall_contacts)
    if (m.walls[c.wall].name == "bottom") bottom.push_back(c.particle);
  if (bottom.empty()) throw ModelError("UCS: no particle touches the bottom wall");
  const Bounds b = disk_bounds(m.particles);
  return nearest(m.particles, b.xmin + b.width() / 2, b.ymin, &bottom);
}

DofMap UcsTest::dofs(const Model& m) const {
  DofMap d(m.particles.size(), rotations_have_stiffness(m.law));
  const int pin = pinned_particle(m);
  d.pin(pin, 0);
  if (m.law.ks == 0 && m.law.dwr != 0) d.pin(pin, 2);
  return d;
}

UcsPoints UcsTest::points(const Model& m) const {
  const Particles& p = m.particles;
  const Bounds b = disk_bounds(p);
  UcsPoints pt{-1, -1, -1, -1};
  if (std::isnan(row_y_)) {
    pt.A = nearest(p, b.xmin, b.ymin + 0.5 * b.height());
    pt.B = nearest(p, b.xmax, b.ymin + 0.5 * b.height());
  }
  for (int k = 0; k < static_cast<int>(p.size()) && !std::isnan(row_y_); ++k) {
    if (std::abs(p.y[k] - row_y_) > 0.5 * p.radius[k]) continue;
    if (pt.A < 0 || p.x[k] < p.x[pt.A]) pt.A = k;
    if (pt.B < 0 || p.x[k] > p.x[pt.B]) pt.B = k;
  }
  if (pt.A < 0 || pt.A == pt.B) throw ModelError("UCS: no measuring row at the given height");
  pt.C = nearest(p, b.xmin + b.width() / 2, b.ymin + 0.75 * b.height());
  pt.D = nearest(p, b.xmin + b.width() / 2, b.ymin + 0.25 * b.height());
  if (pt.C == pt.D)
    throw ModelError("UCS: measuring points C and D coincide; the specimen is too small");
  return pt;
}

int UcsTest::top_wall(const Model& m) const {
  const int w = wall_index(m.walls, "top");
  if (w < 0) throw ModelError("UCS: the model has no top wall");
  return w;
}

UcsFrame UcsTest::frame(const Model& whole) const {
  UcsFrame f;
  f.points = points(whole);
  const Particles& p = whole.particles;
  f.xA = p.x[f.points.A], f.xB = p.x[f.points.B];
  f.yC = p.y[f.points.C], f.yD = p.y[f.points.D];
  f.bounds = disk_bounds(p);
  return f;
}

UcsMeasures UcsTest::measure_at(const UcsFrame& f, const Model& m, const std::vector<double>& u,
                                const std::vector<WallReaction>& reactions, double U) const {
  const UcsPoints& pt = f.points;
  // The four displacements Eq. 29 reads; on a part, the ranks owning the points supply them.
  double v[4] = {0, 0, 0, 0};
  const int want[4] = {pt.A, pt.B, pt.C, pt.D}, comp[4] = {0, 0, 1, 1};
  if (!m.part.active()) {
    for (int k = 0; k < 4; ++k)
      v[k] = u[3 * want[k] + comp[k]];
  } else {
    for (std::size_t p = 0; p < m.owned(); ++p)
      for (int k = 0; k < 4; ++k)
        if (m.part.global_id[p] == want[k]) v[k] = u[3 * p + comp[k]];
    mpi_sum(v, 4);
  }
  UcsMeasures r;
  r.strain_x = (v[1] - v[0]) / (f.xB - f.xA);
  r.strain_y = (v[2] - v[3]) / (f.yC - f.yD);
  r.force = reactions[top_wall(m)].normal;
  const double W = f.bounds.width(), H = f.bounds.height();
  // Eq. 29 with the sign that makes an ordinary material's lateral expansion positive.
  r.nu = -r.strain_x / r.strain_y;
  r.E = U > 0 ? (r.force / W) / (U / H) : 0.0; // Eq. 30
  r.E_internal = (r.force / W) / (-r.strain_y);
  const StrainFit fit = fit_strain(m, f.bounds, u);
  r.fit_strain_x = fit.exx;
  r.fit_strain_y = fit.eyy;
  r.fit_particles = fit.particles;
  r.nu_fit = -fit.exx / fit.eyy;
  r.E_fit = (r.force / W) / (-fit.eyy);
  r.nu_plane_strain = r.nu / (1 + r.nu);                               // Eq. 31
  r.E_plane_strain = r.E * (1 + 2 * r.nu) / ((1 + r.nu) * (1 + r.nu)); // Eq. 32
  return r;
}

} // namespace bdem
