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

PackingPiece TrianglePacking::build_piece(int rank, int ranks) const {
  if (n < 2 || rows < 1) throw std::invalid_argument("triangle packing needs N >= 2 and rows >= 1");
  const double d = diameter, dy = d * std::sqrt(3.0) / 2;
  const long long pair = 2LL * n - 1; // disks in an even row and the odd row above it
  const long long total = (rows / 2) * pair + (rows % 2) * n;
  PackingPiece piece;
  piece.total = total;
  const long long k0 = total * rank / ranks, k1 = total * (rank + 1) / ranks;
  piece.particles.reserve(static_cast<std::size_t>(k1 - k0));
  for (long long k = k0; k < k1; ++k) {
    const long long in = k % pair;
    const bool even = in < n;
    const long long r = 2 * (k / pair) + (even ? 0 : 1), c = even ? in : in - n;
    piece.particles.add((even ? d / 2 : d) + static_cast<double>(c) * d,
                        d / 2 + static_cast<double>(r) * dy, d / 2, density);
    piece.id.push_back(k);
  }
  return piece;
}

} // namespace bdem
