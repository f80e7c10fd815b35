#include "assembly/DofMap.hpp"

#include <bit>
#include <stdexcept>

namespace bdem {

DofMap::DofMap(std::size_t particles, bool rotations)
    : mask_(particles, rotations ? 0b111 : 0b011), first_(particles + 1, 0), rotations_(rotations) {
  renumber();
}

void DofMap::pin(int particle, int component) {
  if (particle < 0 || static_cast<std::size_t>(particle) >= mask_.size() || component < 0 ||
      component > 2)
    throw std::out_of_range("DofMap::pin: no such DOF");
  mask_[particle] &= static_cast<std::uint8_t>(~(1u << component));
  renumber();
}

void DofMap::renumber() {
  for (std::size_t p = 0; p < mask_.size(); ++p)
    first_[p + 1] = first_[p] + std::popcount(mask_[p]);
}

long DofMap::index(std::size_t p, int c) const {
  if (!active(p, c)) return -1;
  const unsigned below = mask_[p] & ((1u << c) - 1u);
  return first_[p] + std::popcount(below);
}

std::vector<double> DofMap::expand(const std::vector<double>& x) const {
  std::vector<double> u(3 * mask_.size(), 0.0);
  for (std::size_t p = 0; p < mask_.size(); ++p) {
    long k = first_[p];
    for (int c = 0; c < 3; ++c)
      if (active(p, c)) u[3 * p + c] = x[k++];
  }
  return u;
}

std::vector<double> DofMap::restrict_to_unknowns(const std::vector<double>& u) const {
  std::vector<double> x(size());
  for (std::size_t p = 0; p < mask_.size(); ++p) {
    long k = first_[p];
    for (int c = 0; c < 3; ++c)
      if (active(p, c)) x[k++] = u[3 * p + c];
  }
  return x;
}

DofMap part_dofs(const DofMap& whole, const Partition& part) {
  DofMap d(part.global_id.size(), whole.rotations());
  for (std::size_t p = 0; p < part.global_id.size(); ++p)
    for (int c = 0; c < (whole.rotations() ? 3 : 2); ++c)
      if (!whole.active(static_cast<std::size_t>(part.global_id[p]), c))
        d.mask_[p] &= static_cast<std::uint8_t>(~(1u << c));
  d.renumber();
  return d;
}

} // namespace bdem
