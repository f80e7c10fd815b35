#include "model/Walls.hpp"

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

} // namespace bdem
