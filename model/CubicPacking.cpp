#include "model/CubicPacking.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace bdem {

namespace {
void check(const CubicPacking& c) {
  if (c.nx < 1 || c.ny < 1 || c.nz < 1 || !(c.diameter > 0))
    throw std::invalid_argument("cubic packing needs nx, ny, nz >= 1 and a positive diameter");
}

// The 18 neighbours of a lattice site: the 3 x 3 x 3 cube about it without its centre and its 8
// corners (offsets with one or two non-zero components).
std::vector<std::array<int, 3>> neighbour_offsets() {
  std::vector<std::array<int, 3>> o;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nonzero = (dx != 0) + (dy != 0) + (dz != 0);
        if (nonzero == 1 || nonzero == 2) o.push_back({dx, dy, dz});
      }
  return o;
}
} // namespace

std::size_t CubicPacking::id(int ix, int iy, int iz) const {
  return static_cast<std::size_t>(ix) +
         static_cast<std::size_t>(nx) *
             (static_cast<std::size_t>(iy) + static_cast<std::size_t>(ny) * iz);
}

std::size_t CubicPacking::size() const {
  return static_cast<std::size_t>(nx) * ny * nz;
}

Particles CubicPacking::build() const {
  check(*this);
  Particles p;
  p.reserve(size());
  p.z.reserve(size());
  const double d = diameter;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix)
        p.add_sphere((ix + 0.5) * d, (iy + 0.5) * d, (iz + 0.5) * d, d / 2, density);
  return p;
}

Bonds CubicPacking::bonds() const {
  check(*this);
  const auto offsets = neighbour_offsets();
  const double d = diameter;
  Bonds b;
  const std::size_t m = bond_count();
  for (auto* v : {&b.nx, &b.ny, &b.nz, &b.length, &b.gap})
    v->reserve(m);
  b.i.reserve(m);
  b.j.reserve(m);
  std::vector<std::pair<std::size_t, const std::array<int, 3>*>> later; // j > i, and its offset
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const std::size_t i = id(ix, iy, iz);
        later.clear();
        for (const auto& o : offsets) {
          const int jx = ix + o[0], jy = iy + o[1], jz = iz + o[2];
          if (jx < 0 || jy < 0 || jz < 0 || jx >= nx || jy >= ny || jz >= nz) continue;
          const std::size_t j = id(jx, jy, jz);
          if (j > i) later.push_back({j, &o});
        }
        std::sort(later.begin(), later.end());
        for (const auto& [j, o] : later) {
          // The offset's own length (1 or sqrt 2 spacings), not the difference of the centres:
          // the normals and lengths are then exact to the last bit and alike across the block.
          const double l =
              std::sqrt(double((*o)[0] * (*o)[0] + (*o)[1] * (*o)[1] + (*o)[2] * (*o)[2]));
          b.i.push_back(static_cast<std::int32_t>(i));
          b.j.push_back(static_cast<std::int32_t>(j));
          b.nx.push_back((*o)[0] / l);
          b.ny.push_back((*o)[1] / l);
          b.nz.push_back((*o)[2] / l);
          b.length.push_back(l * d);
          b.gap.push_back(l * d - d);
        }
      }
  return b;
}

std::size_t CubicPacking::bond_count() const {
  const auto X = static_cast<std::size_t>(nx), Y = static_cast<std::size_t>(ny),
             Z = static_cast<std::size_t>(nz);
  const std::size_t faces = (X - 1) * Y * Z + X * (Y - 1) * Z + X * Y * (Z - 1);
  const std::size_t diagonals =
      2 * ((X - 1) * (Y - 1) * Z + X * (Y - 1) * (Z - 1) + (X - 1) * Y * (Z - 1));
  return faces + diagonals;
}

} // namespace bdem
