#pragma once
// The disk-wall springs of Model::walls as an interaction: tuple k is wall contact k, one
// particle pressed by a normal spring of stiffness kn towards its wall's prescribed displacement.
// Its action at u = 0 is minus the load the prescribed wall displacements apply, and its tangent
// kn n n^T on the particle's translations.
#include <cstddef>
#include <vector>

#include "interactions/Interaction.hpp"
#include "model/Model.hpp"

namespace bdem {

/// How far wall w has advanced into a disk displaced by (ux, uy), along its inward normal: the
/// spring's compression. The spring pushes the disk along +n with kn times it.
inline double wall_compression(const Wall& w, double ux, double uy) {
  return w.nx * (w.ux - ux) + w.ny * (w.uy - uy);
}

class WallSprings : public Interaction {
public:
  /// The contacts of `walls` (the model's own, or an explicit run's moving copy of them) on
  /// particles of `layout`.
  WallSprings(const std::vector<Wall>& walls, const std::vector<WallContact>& contacts,
              const DofLayout& layout);

  std::string style() const override { return "wall_spring"; }
  const DofLayout& layout() const override { return layout_; }
  std::size_t size() const override { return contacts_.size(); }
  int max_arity() const override { return 1; }
  int particles(std::size_t k, std::int32_t* ids) const override {
    ids[0] = contacts_[k].particle;
    return 1;
  }
  void tangent(std::size_t k, double* K) const override;
  void add_internal_force(std::size_t k, const double* u, double* r) const override;
  double energy(std::size_t k, const double* u) const override;

  /// The force the specimen at displacements u exerts on each wall.
  std::vector<WallReaction> reactions(const double* u) const;

private:
  double compression(std::size_t k, const double* u) const;
  const std::vector<Wall>& walls_;
  const std::vector<WallContact>& contacts_;
  DofLayout layout_;
  int cx_, cy_; // the components of the x and y translations
};

/// WallSprings(walls, contacts, layout).reactions(u): u holds the layout's components per
/// particle (3: ux, uy, theta, when not given).
std::vector<WallReaction> wall_reactions(const std::vector<Wall>& walls,
                                         const std::vector<WallContact>& contacts,
                                         const std::vector<double>& u,
                                         const DofLayout& layout = DofLayout::disk2d());

} // namespace bdem
