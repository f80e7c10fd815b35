#pragma once
// A space-filling-curve order of the particles: neighbours in space end up close in the order,
// so contiguous pieces of it are compact patches (a partition across MPI ranks with a short
// boundary) and a matrix numbered in it has its entries near the diagonal.
#include <cstdint>
#include <vector>

#include "model/Particles.hpp"

namespace bdem {

/// Position of (x, y), both in [0, 2^16), along the Hilbert curve that fills that square.
std::uint32_t hilbert_index(std::uint32_t x, std::uint32_t y);

/// The particle ids in the order of the Hilbert curve through their centres (the bounding box
/// mapped onto a 65536 x 65536 grid; ties keep id order, so the result is deterministic).
std::vector<std::int32_t> hilbert_order(const Particles& p);

} // namespace bdem
