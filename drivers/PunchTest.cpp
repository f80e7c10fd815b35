#include "drivers/PunchTest.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "parallel/petsc_runtime.hpp"

namespace bdem {

PunchTest::PunchTest(double displacement, double wall_kn, double width, double center,
                     std::vector<std::string> supports)
    : U_(displacement), kw_(wall_kn), width_(width), center_(center),
      supports_(std::move(supports)) {}

double PunchTest::xa(const Model& m) const {
  const Bounds b = disk_bounds(m.particles);
  const double c = std::isnan(center_) ? b.xmin + 0.5 * b.width() : center_;
  return c - 0.5 * width_;
}

double PunchTest::xb(const Model& m) const {
  return xa(m) + width_;
}

bool PunchTest::pins_x() const {
  return std::find(supports_.begin(), supports_.end(), "left") == supports_.end() &&
         std::find(supports_.begin(), supports_.end(), "right") == supports_.end();
}

void PunchTest::apply(Model& m) const {
  const Bounds b = disk_bounds(m.particles);
  m.walls.clear();
  for (const auto& s : supports_) {
    if (s == "bottom") m.walls.push_back({"bottom", 0, 1, b.ymin, kw_, 0, 0});
    if (s == "left") m.walls.push_back({"left", 1, 0, b.xmin, kw_, 0, 0});
    if (s == "right") m.walls.push_back({"right", -1, 0, -b.xmax, kw_, 0, 0});
  }
  m.walls.push_back({"punch", 0, -1, -b.ymax, kw_, 0, -U_});
  double rmin = std::numeric_limits<double>::infinity();
  for (double r : m.particles.radius)
    rmin = std::min(rmin, r);
  auto contacts = find_wall_contacts(m.particles, m.walls, 1e-6 * rmin);
  const int punch = static_cast<int>(m.walls.size()) - 1;
  const double a = xa(m), bb = xb(m), tol = 1e-9 * rmin;
  // The punch is narrower than the specimen: of the disks touching the top plane it keeps those
  // whose centres lie under it.
  std::erase_if(contacts, [&](const WallContact& c) {
    const double x = m.particles.x[c.particle];
    return c.wall == punch && (x < a - tol || x > bb + tol);
  });
  m.wall_contacts = std::move(contacts);
  if (std::none_of(m.wall_contacts.begin(), m.wall_contacts.end(),
                   [&](const WallContact& c) { return c.wall == punch; }))
    throw ModelError("punch: no top disk has its centre within the punch's x-range [" +
                     std::to_string(a) + ", " + std::to_string(bb) + "] m");
}

int PunchTest::pinned_particle(const Model& m) const {
  if (!pins_x()) return -1;
  const Bounds b = disk_bounds(m.particles);
  const double xc = b.xmin + 0.5 * b.width();
  int best = -1;
  for (const auto& c : m.wall_contacts) {
    if (m.walls[c.wall].name != "bottom") continue;
    const int k = c.particle;
    const double tol = 1e-9 * m.particles.radius[k];
    if (best < 0 || std::abs(m.particles.x[k] - xc) < std::abs(m.particles.x[best] - xc) - tol ||
        (std::abs(std::abs(m.particles.x[k] - xc) - std::abs(m.particles.x[best] - xc)) <= tol &&
         m.particles.x[k] < m.particles.x[best]))
      best = k;
  }
  if (best < 0) throw ModelError("punch: no particle touches the bottom wall");
  return best;
}

DofMap PunchTest::dofs(const Model& m) const {
  DofMap d = model_unknowns(m);
  const int pin = pinned_particle(m);
  if (pin >= 0) d.pin(pin, 0);
  pin_floating(m, d, pin >= 0 ? pin : 0);
  return d;
}

int PunchTest::punch_wall(const Model& m) const {
  const int w = wall_index(m.walls, "punch");
  if (w < 0) throw ModelError("punch: the model has no punch wall");
  return w;
}

PunchMeasures PunchTest::measure(const Model& m, const std::vector<double>& u,
                                 const std::vector<WallReaction>& reactions) const {
  PunchMeasures r;
  const int w = punch_wall(m);
  r.force = reactions[w].normal;
  // A rank's part holds its owned disks' contacts: the sums add up over the ranks.
  double sum[2] = {0, 0};
  for (const auto& c : m.wall_contacts)
    if (c.wall == w)
      sum[0] += -u[m.layout.components * c.particle + m.layout.translation(1)], sum[1] += 1;
  if (m.part.active()) mpi_sum(sum, 2);
  r.contacts = static_cast<int>(sum[1]);
  r.mean_settlement = r.contacts ? sum[0] / r.contacts : 0;
  return r;
}

} // namespace bdem
