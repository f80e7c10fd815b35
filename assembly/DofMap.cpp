#include "assembly/DofMap.hpp"

#include <bit>
#include <stdexcept>

namespace bdem {

namespace {
bool has_rotation(const DofLayout& L, std::uint8_t mask) {
  for (int c = 0; c < L.components; ++c)
    if ((mask >> c & 1u) && L.is_rotation(c)) return true;
  return false;
}
} // namespace

DofMap::DofMap(std::size_t particles, const DofLayout& layout, std::uint8_t mask)
    : layout_(layout), unknown_(static_cast<std::uint8_t>(mask & layout.all())),
      mask_(particles, unknown_), first_(particles + 1, 0),
      rotations_(has_rotation(layout, unknown_)) {
  renumber();
}

DofMap::DofMap(std::size_t particles, bool rotations)
    : DofMap(particles, DofLayout::disk2d(), rotations ? 0b111 : 0b011) {}

void DofMap::pin(int particle, int component) {
  if (particle < 0 || static_cast<std::size_t>(particle) >= mask_.size() || component < 0 ||
      component >= layout_.components)
    throw std::out_of_range("DofMap::pin: no such DOF");
  mask_[particle] &= static_cast<std::uint8_t>(~(1u << component));
  renumber();
}

int DofMap::block_size() const {
  return std::popcount(unknown_);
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
  const std::size_t nc = static_cast<std::size_t>(layout_.components);
  std::vector<double> u(nc * mask_.size(), 0.0);
  for (std::size_t p = 0; p < mask_.size(); ++p) {
    long k = first_[p];
    for (std::size_t c = 0; c < nc; ++c)
      if (active(p, static_cast<int>(c))) u[nc * p + c] = x[k++];
  }
  return u;
}

std::vector<double> DofMap::restrict_to_unknowns(const std::vector<double>& u) const {
  const std::size_t nc = static_cast<std::size_t>(layout_.components);
  std::vector<double> x(size());
  for (std::size_t p = 0; p < mask_.size(); ++p) {
    long k = first_[p];
    for (std::size_t c = 0; c < nc; ++c)
      if (active(p, static_cast<int>(c))) x[k++] = u[nc * p + c];
  }
  return x;
}

DofMap part_dofs(const DofMap& whole, const Partition& part) {
  DofMap d(part.global_id.size(), whole.layout_, whole.unknown_);
  for (std::size_t p = 0; p < part.global_id.size(); ++p)
    d.mask_[p] = whole.mask_[static_cast<std::size_t>(part.global_id[p])];
  d.renumber();
  return d;
}

} // namespace bdem
