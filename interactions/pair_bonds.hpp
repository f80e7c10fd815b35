#pragma once
// What every law over the model's pair bonds (Model::bonds: bond k joins i[k] and j[k]) shares,
// whatever its springs: the tuples of its static interaction (PairBonds), and, for its dynamic
// part, each particle's list of bonds (BondIncidence), through which the particle pass gathers
// the bonds' nodal forces and a contact asks whether an intact bond joins two particles.
// A law writes only its kinematics, forces, tangent and energy (interactions/bonded_disk,
// interactions/central).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "interactions/Interaction.hpp"
#include "model/Model.hpp"

namespace bdem {

/// The static interaction of a pair-bond law: tuple k is bond k, (i, j), on particles of
/// `layout`. The model is read, not copied: build it after the model's bonds.
class PairBonds : public BondInteraction {
public:
  const DofLayout& layout() const final { return layout_; }
  std::size_t size() const final { return m_.bonds.size(); }
  int max_arity() const final { return 2; }
  int particles(std::size_t k, std::int32_t* ids) const final {
    ids[0] = m_.bonds.i[k];
    ids[1] = m_.bonds.j[k];
    return 2;
  }

protected:
  PairBonds(const Model& m, const DofLayout& layout) : m_(m), layout_(layout) {}
  const Model& m_;

private:
  DofLayout layout_;
};

/// Each particle's bonds, as compressed rows: the entries of particle p are
/// entry[ptr[p]] .. entry[ptr[p + 1] - 1], each 2 b + (0 when p is bond b's i, 1 when its j), in
/// bond order.
struct BondIncidence {
  std::vector<long> ptr;
  std::vector<std::uint32_t> entry;

  BondIncidence() = default;
  /// Of n particles and the bonds (bi[b], bj[b]); std::length_error past 2^31 bonds.
  BondIncidence(const std::vector<std::int32_t>& bi, const std::vector<std::int32_t>& bj,
                std::size_t n);

  static std::size_t bond(std::uint32_t e) { return e >> 1; }
  static bool is_j(std::uint32_t e) { return (e & 1) != 0; }

  /// Whether an intact bond (broken[b] == BondBreak::none) joins particles a and b.
  bool joins(std::int32_t a, std::int32_t b, const std::vector<std::int32_t>& bi,
             const std::vector<std::int32_t>& bj, const std::vector<BondBreak>& broken) const {
    for (long e = ptr[a]; e < ptr[a + 1]; ++e) {
      const std::size_t k = bond(entry[e]);
      if (broken[k] == BondBreak::none && (bi[k] == b || bj[k] == b)) return true;
    }
    return false;
  }
};

} // namespace bdem
