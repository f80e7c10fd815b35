#include "model/Walls.hpp"

#include <algorithm>

namespace bdem {

int wall_index(const std::vector<Wall>& walls, const std::string& name) {
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (walls[w].name == name) return static_cast<int>(w);
  return -1;
}

std::vector<WallContact> find_wall_contacts(const Particles& p, const std::vector<Wall>& walls,
                                            double tolerance) {
  std::vector<WallContact> c;
  for (int w = 0; w < static_cast<int>(walls.size()); ++w) {
    const Wall& wl = walls[w];
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double clearance = wl.nx * p.x[k] + wl.ny * p.y[k] - wl.offset - p.radius[k];
      if (clearance <= tolerance) c.push_back({w, static_cast<int>(k)});
    }
  }
  return c;
}

std::vector<WallReaction> wall_reactions(const std::vector<Wall>& walls,
                                         const std::vector<WallContact>& contacts,
                                         const std::vector<double>& u) {
  std::vector<WallReaction> r(walls.size());
  for (const auto& c : contacts) {
    const Wall& w = walls[c.wall];
    // Spring compression along the inward normal: the wall advanced into the disk by this much.
    const double dx = w.ux - u[3 * c.particle], dy = w.uy - u[3 * c.particle + 1];
    const double compression = w.nx * dx + w.ny * dy;
    const double f = w.kn * compression; // pushes the disk along +n, the wall along -n
    r[c.wall].fx -= f * w.nx;
    r[c.wall].fy -= f * w.ny;
    r[c.wall].normal += f;
  }
  return r;
}

void wall_spring_stiffness(const Wall& w, double K[36]) {
  std::fill(K, K + 36, 0.0);
  K[0] = w.kn * w.nx * w.nx;
  K[1] = K[6] = w.kn * w.nx * w.ny;
  K[7] = w.kn * w.ny * w.ny;
}

} // namespace bdem
