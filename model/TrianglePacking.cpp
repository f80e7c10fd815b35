#include "model/TrianglePacking.hpp"

#include <cmath>
#include <stdexcept>

namespace bdem {

double TrianglePacking::height() const {
  return (rows - 1) * diameter * std::sqrt(3.0) / 2 + diameter;
}

Particles TrianglePacking::build() const {
  if (n < 2 || rows < 1) throw std::invalid_argument("triangle packing needs N >= 2 and rows >= 1");
  Particles p;
  const double d = diameter, dy = d * std::sqrt(3.0) / 2;
  p.reserve(static_cast<std::size_t>(rows) * n);
  for (int r = 0; r < rows; ++r) {
    const bool even = r % 2 == 0;
    const int count = even ? n : n - 1;
    const double x0 = even ? d / 2 : d;
    for (int c = 0; c < count; ++c)
      p.add(x0 + c * d, d / 2 + r * dy, d / 2, density);
  }
  return p;
}

} // namespace bdem
