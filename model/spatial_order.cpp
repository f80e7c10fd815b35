#include "model/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace bdem {

// The iterative form of the curve's recursive definition: at each level take the quadrant, and
// rotate/flip the remaining coordinates into that quadrant's frame.
std::uint32_t hilbert_index(std::uint32_t x, std::uint32_t y) {
  std::uint32_t d = 0;
  for (std::uint32_t s = 1u << 15; s > 0; s >>= 1) {
    const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += s * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = s - 1 - (x & (s - 1));
        y = s - 1 - (y & (s - 1));
      }
      std::swap(x, y);
    }
    x &= s - 1;
    y &= s - 1;
  }
  return d;
}

std::vector<std::int32_t> hilbert_order(const Particles& p) {
  const std::size_t n = p.size();
  std::vector<std::int32_t> order(n);
  if (n == 0) return order;
  const auto [x0, x1] = std::minmax_element(p.x.begin(), p.x.end());
  const auto [y0, y1] = std::minmax_element(p.y.begin(), p.y.end());
  // One scale for both axes keeps the curve's cells square, whatever the aspect ratio.
  const double span = std::max(*x1 - *x0, *y1 - *y0);
  const double scale = span > 0 ? 65535.0 / span : 0.0;
  std::vector<std::pair<std::uint32_t, std::int32_t>> key(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto gx = static_cast<std::uint32_t>(std::lround((p.x[k] - *x0) * scale));
    const auto gy = static_cast<std::uint32_t>(std::lround((p.y[k] - *y0) * scale));
    key[k] = {hilbert_index(gx, gy), static_cast<std::int32_t>(k)};
  }
  std::sort(key.begin(), key.end());
  for (std::size_t k = 0; k < n; ++k)
    order[k] = key[k].second;
  return order;
}

} // namespace bdem
