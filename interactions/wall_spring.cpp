#include "interactions/wall_spring.hpp"

#include <algorithm>
#include <stdexcept>

namespace bdem {

WallSprings::WallSprings(const std::vector<Wall>& walls, const std::vector<WallContact>& contacts,
                         const DofLayout& layout)
    : walls_(walls), contacts_(contacts), layout_(layout), cx_(layout.translation(0)),
      cy_(layout.translation(1)) {
  if (cx_ < 0 || cy_ < 0) throw std::invalid_argument("wall springs need x and y translations");
}

double WallSprings::compression(std::size_t k, const double* u) const {
  const WallContact& c = contacts_[k];
  const std::size_t at = static_cast<std::size_t>(layout_.components) * c.particle;
  return wall_compression(walls_[c.wall], u[at + cx_], u[at + cy_]);
}

void WallSprings::tangent(std::size_t k, double* K) const {
  const Wall& w = walls_[contacts_[k].wall];
  const int nc = layout_.components;
  std::fill(K, K + nc * nc, 0.0);
  K[cx_ * nc + cx_] = w.kn * w.nx * w.nx;
  K[cx_ * nc + cy_] = K[cy_ * nc + cx_] = w.kn * w.nx * w.ny;
  K[cy_ * nc + cy_] = w.kn * w.ny * w.ny;
}

void WallSprings::add_internal_force(std::size_t k, const double* u, double* r) const {
  const WallContact& c = contacts_[k];
  const Wall& w = walls_[c.wall];
  const double f = w.kn * compression(k, u); // pushes the disk along +n
  const std::size_t at = static_cast<std::size_t>(layout_.components) * c.particle;
  r[at + cx_] -= f * w.nx;
  r[at + cy_] -= f * w.ny;
}

double WallSprings::energy(std::size_t k, const double* u) const {
  const double comp = compression(k, u);
  return 0.5 * walls_[contacts_[k].wall].kn * comp * comp;
}

std::vector<WallReaction> WallSprings::reactions(const double* u) const {
  std::vector<WallReaction> r(walls_.size());
  for (std::size_t k = 0; k < contacts_.size(); ++k) {
    const WallContact& c = contacts_[k];
    const Wall& w = walls_[c.wall];
    const double f = w.kn * compression(k, u); // pushes the disk along +n, the wall along -n
    r[c.wall].fx -= f * w.nx;
    r[c.wall].fy -= f * w.ny;
    r[c.wall].normal += f;
  }
  return r;
}

std::vector<WallReaction> wall_reactions(const std::vector<Wall>& walls,
                                         const std::vector<WallContact>& contacts,
                                         const std::vector<double>& u, const DofLayout& layout) {
  return WallSprings(walls, contacts, layout).reactions(u.data());
}

} // namespace bdem
