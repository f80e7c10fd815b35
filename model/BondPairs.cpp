#include "model/BondPairs.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace bdem {

Bonds bonds_of_pairs(const Particles& p, const std::vector<BondPair>& pairs) {
  Bonds b;
  const bool three = p.is_3d();
  const auto n = static_cast<std::int64_t>(p.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::int32_t a = pairs[k].i, q = pairs[k].j;
    if (a < 0 || q >= n || a >= q ||
        (k > 0 && !(pairs[k - 1].i < a || (pairs[k - 1].i == a && pairs[k - 1].j < q))))
      throw std::invalid_argument("bonds_of_pairs: pair " + std::to_string(k) + " (" +
                                  std::to_string(a) + ", " + std::to_string(q) +
                                  ") is not in ascending order with i < j < " + std::to_string(n));
    // find_bonds' arithmetic, term for term.
    const double dx = p.x[q] - p.x[a], dy = p.y[q] - p.y[a];
    const double dz = three ? p.z[q] - p.z[a] : 0.0;
    const double l = three ? std::sqrt(dx * dx + dy * dy + dz * dz) : std::sqrt(dx * dx + dy * dy);
    if (!(l > 0))
      throw std::invalid_argument("bonds_of_pairs: particles " + std::to_string(a) + " and " +
                                  std::to_string(q) + " have the same centre");
    b.i.push_back(a);
    b.j.push_back(q);
    b.nx.push_back(dx / l);
    b.ny.push_back(dy / l);
    if (three) b.nz.push_back(dz / l);
    b.length.push_back(l);
    b.gap.push_back(l - p.radius[a] - p.radius[q]);
  }
  return b;
}

std::vector<BondPair> pairs_of(const Bonds& b) {
  std::vector<BondPair> pairs(b.size());
  for (std::size_t k = 0; k < b.size(); ++k)
    pairs[k] = {b.i[k], b.j[k]};
  return pairs;
}

std::vector<BondPair> pairs_without(const std::vector<BondPair>& pairs, std::size_t particles,
                                    const std::vector<long>& dropped) {
  std::vector<std::int32_t> new_id(particles);
  std::size_t next = 0;
  std::int32_t kept = 0;
  for (std::size_t k = 0; k < particles; ++k) {
    if (next < dropped.size() && static_cast<std::size_t>(dropped[next]) == k) {
      ++next;
      new_id[k] = -1;
    } else {
      new_id[k] = kept++;
    }
  }
  // Renumbering keeps the order: the pairs stay ascending.
  std::vector<BondPair> left;
  for (const BondPair& pr : pairs) {
    const auto i = new_id[static_cast<std::size_t>(pr.i)],
               j = new_id[static_cast<std::size_t>(pr.j)];
    if (i >= 0 && j >= 0) left.push_back({i, j});
  }
  return left;
}

} // namespace bdem
