#pragma once
// The planar walls' springs (model/Walls.hpp, the law in interactions/wall_spring.hpp) in an
// explicit run: each disk-wall contact of the model is a normal spring kn n n^T between the
// disk's translation and the wall's prescribed displacement. The walls move between steps; the
// springs book the work their motion does, as the leapfrog's energy books need it.
//
// Unlike the other interactions, whose forces at n+1 come from the state at the step's end, a
// wall spring's force at n comes from u(n) and the walls' positions at the step's end (where the
// driver has put them before the step): update() runs before the particle pass, on the state at
// the step's start.
#include <utility>
#include <vector>

#include "interactions/Interaction.hpp"
#include "model/Walls.hpp"

namespace bdem {

class WallSpringDynamics final : public DynamicInteraction {
public:
  /// The springs of `contacts` to `walls`, among `disks` particles of layout L (whose first two
  /// translations they push).
  WallSpringDynamics(std::vector<Wall> walls, const std::vector<WallContact>& contacts,
                     std::size_t disks, const DofLayout& L);

  std::string style() const override { return "wall_spring"; }
  /// Forces from u(n) (the state at the step's start) and the walls' positions. Returns the
  /// springs' energy at n, and books the work of the walls' motion since the last update.
  double update(const MotionState& s, double dt) override;
  void gather(std::size_t p0, std::size_t p1, double* f) const override;
  void save(SavedState& out) const override;
  void restore(const SavedState& in) override;

  const std::vector<Wall>& walls() const { return walls_; }
  /// Wall w's displacement: where it starts when `placed` (before the first step), else where it
  /// has moved to by the end of the next step (its work counts).
  void set_displacement(std::size_t w, double ux, double uy, bool placed);
  /// Done on the springs by the walls' motion, from the start to the last update.
  double work() const { return work_; }
  bool empty() const { return particle_.empty(); }

private:
  std::vector<Wall> walls_;
  std::size_t n_;
  int nc_, cx_, cy_; // components per particle; those of the x and y translations
  std::vector<int> particle_, wall_;
  std::vector<double> fx_, fy_;                 // force per particle (empty without springs)
  std::vector<std::pair<double, double>> prev_; // each wall's displacement at the last update
  std::vector<double> comp_prev_;               // each spring's last compression
  double work_ = 0;
};

} // namespace bdem
