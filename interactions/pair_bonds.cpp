#include "interactions/pair_bonds.hpp"

#include <cstdint>
#include <stdexcept>

namespace bdem {

BondIncidence::BondIncidence(const std::vector<std::int32_t>& bi,
                             const std::vector<std::int32_t>& bj, std::size_t n) {
  const std::size_t m = bi.size();
  if (bj.size() != m) throw std::invalid_argument("BondIncidence: one j per i");
  if (2 * m + 1 > UINT32_MAX) throw std::length_error("explicit solver: too many bonds");
  ptr.assign(n + 1, 0);
  for (std::size_t b = 0; b < m; ++b)
    ++ptr[bi[b] + 1], ++ptr[bj[b] + 1];
  for (std::size_t k = 0; k < n; ++k)
    ptr[k + 1] += ptr[k];
  entry.resize(static_cast<std::size_t>(ptr[n]));
  std::vector<long> fill(ptr.begin(), ptr.end() - 1);
  for (std::size_t b = 0; b < m; ++b) {
    entry[fill[bi[b]]++] = static_cast<std::uint32_t>(2 * b);
    entry[fill[bj[b]]++] = static_cast<std::uint32_t>(2 * b + 1);
  }
}

} // namespace bdem
