#include "drivers/UcsTest.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "parallel/petsc_runtime.hpp"

namespace bdem {
namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

// A particle chosen by a rule (nearest to a point, leftmost in a row): its distance or key, its
// position and radius, and its id in the whole model (-1: none).
struct Pick {
  double key = inf, x = 0, y = 0, r = 0;
  std::int64_t id = -1;
};

std::int64_t whole_id(const Model& m, std::size_t k) {
  return m.part.active() ? m.part.global_id[k] : static_cast<std::int64_t>(k);
}

// On a rank's part, every rank's pick in whole-id order, reduced by the same rule that chose
// each; so the choice is that of one process scanning the whole model in id order.
template <class Better>
Pick over_ranks(const Model& m, Pick mine, Better better) {
  if (!m.part.active()) return mine;
  const std::vector<double> mine_v = {mine.key, mine.x, mine.y, mine.r,
                                      static_cast<double>(mine.id)};
  const std::vector<double> all = mpi_allgather(mine_v);
  std::vector<Pick> picks;
  for (std::size_t q = 0; q < all.size(); q += 5)
    if (all[q + 4] >= 0)
      picks.push_back(
          {all[q], all[q + 1], all[q + 2], all[q + 3], static_cast<std::int64_t>(all[q + 4])});
  std::sort(picks.begin(), picks.end(), [](const Pick& a, const Pick& b) { return a.id < b.id; });
  Pick best;
  for (const Pick& c : picks)
    if (best.id < 0 || better(c, best)) best = c;
  return best;
}

// Nearest particle to (x, y) among those this rank answers for (or `among`); ties (to 1e-9 of
// the radius) go to the smaller x, then smaller id.
Pick nearest(const Model& m, double x, double y, const std::vector<int>* among = nullptr) {
  const Particles& p = m.particles;
  const auto better = [](const Pick& c, const Pick& b) {
    const double tol = 1e-9 * c.r;
    return c.key < b.key - tol || (std::abs(c.key - b.key) <= tol && c.x < b.x - tol);
  };
  Pick best;
  auto consider = [&](int k) {
    const Pick c{std::hypot(p.x[k] - x, p.y[k] - y), p.x[k], p.y[k], p.radius[k], whole_id(m, k)};
    if (best.id < 0 || better(c, best)) best = c;
  };
  if (among)
    for (int k : *among)
      consider(k);
  else
    for (int k = 0; k < static_cast<int>(m.owned()); ++k)
      consider(k);
  return over_ranks(m, best, better);
}

Bounds specimen_bounds(const Model& m) {
  return m.part.active() ? m.part.bounds : disk_bounds(m.particles);
}
} // namespace

namespace {
// Least squares of [1, x, y] over the particles [0, n) of p inside the middle `fraction` of b;
// `reduce` adds the sums up over the ranks of a distributed model.
template <class Reduce>
StrainFit fit_in(const Particles& p, std::size_t n, const Bounds& b, const std::vector<double>& u,
                 std::size_t nc, double fraction, Reduce reduce) {
  const double xc = b.xmin + 0.5 * b.width(), yc = b.ymin + 0.5 * b.height();
  const double hx = 0.5 * fraction * b.width(), hy = 0.5 * fraction * b.height();
  // Normal equations of [1, x, y] for ux and uy, centred for conditioning; 3x3, solved by
  // Cramer's rule: the central part holds hundreds of disks in any specimen worth fitting.
  double S[3][3] = {}, rx[3] = {}, ry[3] = {}, count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = p.x[k] - xc, dy = p.y[k] - yc;
    if (std::abs(dx) > hx || std::abs(dy) > hy) continue;
    const double phi[3] = {1, dx, dy};
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c)
        S[a][c] += phi[a] * phi[c];
      rx[a] += phi[a] * u[nc * k];
      ry[a] += phi[a] * u[nc * k + 1];
    }
    count += 1;
  }
  double sums[16]; // added up over the ranks in one reduction
  std::copy(&S[0][0], &S[0][0] + 9, sums);
  std::copy(rx, rx + 3, sums + 9);
  std::copy(ry, ry + 3, sums + 12);
  sums[15] = count;
  reduce(sums, 16);
  std::copy(sums, sums + 9, &S[0][0]);
  std::copy(sums + 9, sums + 12, rx);
  std::copy(sums + 12, sums + 15, ry);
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

StrainFit fit_strain(const Particles& p, const std::vector<double>& u, double fraction,
                     int components) {
  return fit_in(p, p.size(), disk_bounds(p), u, static_cast<std::size_t>(components), fraction,
                [](double*, int) {});
}

StrainFit fit_strain(const Model& m, const Bounds& bounds, const std::vector<double>& u,
                     double fraction) {
  const auto nc = static_cast<std::size_t>(m.layout.components);
  if (!m.part.active())
    return fit_in(m.particles, m.particles.size(), bounds, u, nc, fraction, [](double*, int) {});
  return fit_in(m.particles, m.owned(), bounds, u, nc, fraction, mpi_sum);
}

double triangle_measure_row_y(double d, int rows) {
  return d / 2 + (rows / 2) * d * std::sqrt(3.0) / 2;
}

void UcsTest::apply(Model& m) const {
  const Bounds b = specimen_bounds(m);
  m.walls.clear();
  Wall bottom{"bottom", 0, 1, b.ymin, kw_, 0, 0};
  Wall top{"top", 0, -1, -b.ymax, kw_, 0, -U_};
  m.walls = {bottom, top};
  double rmin = inf;
  for (double r : m.particles.radius)
    rmin = std::min(rmin, r);
  if (m.part.active()) { // the whole model's smallest radius sets the tolerance
    double neg = -rmin;
    mpi_max(&neg, 1);
    rmin = -neg;
  }
  m.wall_contacts = find_wall_contacts(m.particles, m.walls, 1e-6 * rmin);
  // A part keeps its owned disks' contacts: a ghost's belong to the rank owning it.
  std::erase_if(m.wall_contacts, [&](const WallContact& c) {
    return static_cast<std::size_t>(c.particle) >= m.owned();
  });
}

int UcsTest::pinned_particle(const Model& m) const {
  std::vector<int> bottom;
  for (const auto& c : m.wall_contacts)
    if (m.walls[c.wall].name == "bottom") bottom.push_back(c.particle);
  const Bounds b = specimen_bounds(m);
  const Pick pin = nearest(m, b.xmin + b.width() / 2, b.ymin, &bottom);
  if (pin.id < 0) throw ModelError("UCS: no particle touches the bottom wall");
  return static_cast<int>(pin.id);
}

DofMap UcsTest::dofs(const Model& m) const {
  DofMap d = model_unknowns(m);
  const int pin = pinned_particle(m);
  // On a part the pinned disk may be owned here, a ghost here (its column is pinned too), or
  // elsewhere.
  int k = pin;
  if (m.part.active()) {
    const auto& ids = m.part.global_id;
    const auto it = std::find(ids.begin(), ids.end(), pin);
    k = it == ids.end() ? -1 : static_cast<int>(it - ids.begin());
  }
  if (k < 0) return d;
  d.pin(k, 0);
  pin_floating(m, d, k);
  return d;
}

namespace {
struct PointPicks {
  Pick A, B, C, D;
};
} // namespace

static PointPicks pick_points(const Model& m, double row_y) {
  const Particles& p = m.particles;
  const Bounds b = specimen_bounds(m);
  PointPicks pt;
  if (std::isnan(row_y)) {
    pt.A = nearest(m, b.xmin, b.ymin + 0.5 * b.height());
    pt.B = nearest(m, b.xmax, b.ymin + 0.5 * b.height());
  } else {
    // The row's leftmost and rightmost disks, the first in id order among equals.
    const auto left = [](const Pick& c, const Pick& o) { return c.key < o.key; };
    Pick A, B;
    for (int k = 0; k < static_cast<int>(m.owned()); ++k) {
      if (std::abs(p.y[k] - row_y) > 0.5 * p.radius[k]) continue;
      const Pick a{p.x[k], p.x[k], p.y[k], p.radius[k], whole_id(m, k)};
      const Pick bk{-p.x[k], p.x[k], p.y[k], p.radius[k], whole_id(m, k)};
      if (A.id < 0 || left(a, A)) A = a;
      if (B.id < 0 || left(bk, B)) B = bk;
    }
    pt.A = over_ranks(m, A, left);
    pt.B = over_ranks(m, B, left);
  }
  if (pt.A.id < 0 || pt.A.id == pt.B.id)
    throw ModelError("UCS: no measuring row at the given height");
  pt.C = nearest(m, b.xmin + b.width() / 2, b.ymin + 0.75 * b.height());
  pt.D = nearest(m, b.xmin + b.width() / 2, b.ymin + 0.25 * b.height());
  if (pt.C.id == pt.D.id)
    throw ModelError("UCS: measuring points C and D coincide; the specimen is too small");
  return pt;
}

UcsPoints UcsTest::points(const Model& m) const {
  const PointPicks pt = pick_points(m, row_y_);
  return {static_cast<int>(pt.A.id), static_cast<int>(pt.B.id), static_cast<int>(pt.C.id),
          static_cast<int>(pt.D.id)};
}

double UcsTest::width(const Model& m) const {
  return specimen_bounds(m).width();
}
double UcsTest::height(const Model& m) const {
  return specimen_bounds(m).height();
}

int UcsTest::top_wall(const Model& m) const {
  const int w = wall_index(m.walls, "top");
  if (w < 0) throw ModelError("UCS: the model has no top wall");
  return w;
}

UcsFrame UcsTest::frame(const Model& m) const {
  const PointPicks pt = pick_points(m, row_y_);
  UcsFrame f;
  f.points = {static_cast<int>(pt.A.id), static_cast<int>(pt.B.id), static_cast<int>(pt.C.id),
              static_cast<int>(pt.D.id)};
  f.xA = pt.A.x, f.xB = pt.B.x;
  f.yC = pt.C.y, f.yD = pt.D.y;
  f.bounds = specimen_bounds(m);
  return f;
}

UcsMeasures UcsTest::measure_at(const UcsFrame& f, const Model& m, const std::vector<double>& u,
                                const std::vector<WallReaction>& reactions, double U) const {
  const UcsPoints& pt = f.points;
  // The four displacements Eq. 29 reads; on a part, the ranks owning the points supply them.
  double v[4] = {0, 0, 0, 0};
  const int nc = m.layout.components, ux = m.layout.translation(0), uy = m.layout.translation(1);
  const int want[4] = {pt.A, pt.B, pt.C, pt.D}, comp[4] = {ux, ux, uy, uy};
  if (!m.part.active()) {
    for (int k = 0; k < 4; ++k)
      v[k] = u[nc * want[k] + comp[k]];
  } else {
    for (std::size_t p = 0; p < m.owned(); ++p)
      for (int k = 0; k < 4; ++k)
        if (m.part.global_id[p] == want[k]) v[k] = u[nc * p + comp[k]];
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
