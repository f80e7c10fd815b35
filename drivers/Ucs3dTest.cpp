#include "drivers/Ucs3dTest.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace bdem {
namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

// The particle nearest to `x` among `among` (all when empty), the first in id order among equals
// (to 1e-9 of the spacing: the lattice's points are often equidistant from a target).
int nearest(const Particles& p, const double x[3], const std::vector<int>& among = {}) {
  int best = -1;
  double best_d = inf;
  auto consider = [&](int k) {
    const double d = std::hypot(p.x[k] - x[0], p.y[k] - x[1], p.z[k] - x[2]);
    if (best < 0 || d < best_d - 1e-9 * p.radius[k]) best = k, best_d = d;
  };
  if (among.empty())
    for (int k = 0; k < static_cast<int>(p.size()); ++k)
      consider(k);
  else
    for (int k : among)
      consider(k);
  return best;
}

double coordinate(const Particles& p, std::size_t k, int a) {
  return a == 0 ? p.x[k] : a == 1 ? p.y[k] : p.z[k];
}
} // namespace

Box3 sphere_bounds(const Particles& p) {
  Box3 b{{inf, inf, inf}, {-inf, -inf, -inf}};
  for (std::size_t k = 0; k < p.size(); ++k)
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::min(b.lo[a], coordinate(p, k, a) - p.radius[k]);
      b.hi[a] = std::max(b.hi[a], coordinate(p, k, a) + p.radius[k]);
    }
  return b;
}

StrainFit3d fit_strain_3d(const Particles& p, const std::vector<double>& u, double fraction) {
  const Box3 b = sphere_bounds(p);
  // Normal equations of [1, dx, dy, dz] (centred) for ux, uy, uz.
  Eigen::Matrix4d S = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 3> R = Eigen::Matrix<double, 4, 3>::Zero();
  StrainFit3d f;
  for (std::size_t k = 0; k < p.size(); ++k) {
    Eigen::Vector4d phi(1, 0, 0, 0);
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      phi(a + 1) = coordinate(p, k, a) - b.mid(a);
      inside = inside && std::abs(phi(a + 1)) <= 0.5 * fraction * b.extent(a) * (1 + 1e-12);
    }
    if (!inside) continue;
    S += phi * phi.transpose();
    for (int c = 0; c < 3; ++c)
      R.col(c) += phi * u[3 * k + c];
    ++f.particles;
  }
  const Eigen::LDLT<Eigen::Matrix4d> ldlt(S);
  const double scale = S.diagonal().maxCoeff();
  if (f.particles < 4 || ldlt.info() != Eigen::Success ||
      !(ldlt.vectorD().cwiseAbs().minCoeff() > 1e-12 * scale))
    throw ModelError("UCS: the block's interior (the middle half along each axis) holds too few "
                     "particles to fit a 3D strain; take more along each axis");
  const Eigen::Matrix<double, 4, 3> C = ldlt.solve(R); // row 1 + b: d/dx_b
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < 3; ++c)
      f.G[a][c] = C(c + 1, a);
  return f;
}

void Ucs3dTest::apply(Model& m) const {
  const Box3 b = sphere_bounds(m.particles);
  m.walls = {Wall{"bottom", 0, 1, b.lo[1], kw_, 0, 0}, Wall{"top", 0, -1, -b.hi[1], kw_, 0, -U_}};
  double rmin = inf;
  for (double r : m.particles.radius)
    rmin = std::min(rmin, r);
  m.wall_contacts = find_wall_contacts(m.particles, m.walls, 1e-6 * rmin);
}

std::vector<int> Ucs3dTest::pinned_particles(const Model& m) const {
  std::vector<int> bottom;
  for (const auto& c : m.wall_contacts)
    if (m.walls[c.wall].name == "bottom") bottom.push_back(c.particle);
  std::sort(bottom.begin(), bottom.end());
  if (bottom.empty()) throw ModelError("UCS: no particle touches the bottom platen");
  const Box3 b = sphere_bounds(m.particles);
  const double centre[3] = {b.mid(0), b.lo[1], b.mid(2)}, edge[3] = {b.hi[0], b.lo[1], b.mid(2)};
  const int first = nearest(m.particles, centre, bottom);
  if (plane_strain_) return {first, -1};
  const int second = nearest(m.particles, edge, bottom);
  if (second == first || std::abs(m.particles.x[second] - m.particles.x[first]) <= 0)
    throw ModelError("UCS: the bottom platen holds no two particles apart in x to pin");
  return {first, second};
}

DofMap Ucs3dTest::dofs(const Model& m) const {
  DofMap d = model_unknowns(m);
  const int ux = m.layout.translation(0), uz = m.layout.translation(2);
  const std::vector<int> pins = pinned_particles(m);
  if (plane_strain_) {
    for (int k = 0; k < static_cast<int>(m.particles.size()); ++k)
      d.pin(k, uz);
    d.pin(pins[0], ux);
    return d;
  }
  d.pin(pins[0], ux);
  d.pin(pins[0], uz);
  d.pin(pins[1], uz);
  return d;
}

Ucs3dPoints Ucs3dTest::points(const Model& m) const {
  const Box3 b = sphere_bounds(m.particles);
  const double H = b.extent(1);
  const double a[3] = {b.lo[0], b.mid(1), b.mid(2)}, bb[3] = {b.hi[0], b.mid(1), b.mid(2)};
  const double c[3] = {b.mid(0), b.lo[1] + 0.75 * H, b.mid(2)},
               d[3] = {b.mid(0), b.lo[1] + 0.25 * H, b.mid(2)};
  const Ucs3dPoints pt{nearest(m.particles, a), nearest(m.particles, bb), nearest(m.particles, c),
                       nearest(m.particles, d)};
  const Particles& p = m.particles;
  if (!(p.x[pt.B] > p.x[pt.A]) || !(p.y[pt.C] > p.y[pt.D]))
    throw ModelError("UCS: the measuring points A, B (or C, D) coincide; the block is too small");
  return pt;
}

Ucs3dMeasures Ucs3dTest::measure(const Model& m, const std::vector<double>& u,
                                 const std::vector<WallReaction>& reactions) const {
  const Particles& p = m.particles;
  const int nc = m.layout.components, ux = m.layout.translation(0), uy = m.layout.translation(1);
  const Ucs3dPoints pt = points(m);
  const Box3 b = sphere_bounds(p);
  const double W = b.extent(0), H = b.extent(1), D = b.extent(2);
  Ucs3dMeasures r;
  r.strain_x = (u[nc * pt.B + ux] - u[nc * pt.A + ux]) / (p.x[pt.B] - p.x[pt.A]);
  r.strain_y = (u[nc * pt.C + uy] - u[nc * pt.D + uy]) / (p.y[pt.C] - p.y[pt.D]);
  const int top = wall_index(m.walls, "top");
  if (top < 0) throw ModelError("UCS: the model has no top platen");
  r.force = reactions[top].normal;
  const double stress = r.force / (W * D);
  r.nu = -r.strain_x / r.strain_y;       // Eq. 29
  r.E = stress / (U_ / H);               // Eq. 30, on the section W x D
  r.E_internal = stress / (-r.strain_y); // the C-D strain
  const StrainFit3d fit = fit_strain_3d(p, u);
  for (int a = 0; a < 3; ++a)
    r.fit_strain[a] = fit.G[a][a];
  r.fit_particles = fit.particles;
  r.nu_fit = -fit.G[0][0] / fit.G[1][1];
  r.nu_fit_z = -fit.G[2][2] / fit.G[1][1];
  r.E_fit = stress / std::abs(fit.G[1][1]);
  return r;
}

} // namespace bdem
