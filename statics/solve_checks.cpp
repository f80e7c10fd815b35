#include "statics/solve_checks.hpp"

#include <algorithm>
#include <cmath>

#include "assembly/assemble_stiffness.hpp"
#include "interactions/model_forces.hpp"
#include "interactions/wall_spring.hpp"
#include "parallel/petsc_runtime.hpp"

namespace bdem {
double norm(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x * x;
  return std::sqrt(s);
}

// The checks and measures after a solve, whichever way it went.
void finish_static(const Model& model, const DofMap& dofs, const std::vector<double>& f,
                   const std::vector<double>& x, StaticResult& r) {
  double bad = 0;
  for (double v : x)
    if (!std::isfinite(v)) bad = 1;
  if (model.part.active()) mpi_max(&bad, 1); // every rank stops, or none
  if (bad) throw ModelError("the solve produced non-finite displacements");
  r.u = dofs.expand(x);
  // Independent check from the bond law itself: net force on every unknown should vanish. A
  // rank's part holds every bond of its owned particles, so their net forces are complete (the
  // ghosts' are not, and are another rank's to check); the wall contacts are the owned ones.
  const auto net = residual_forces(model, r.u);
  double most[2] = {0, 0}; // max |f|, max |net|
  for (double v : f)
    most[0] = std::max(most[0], std::abs(v));
  const int nc = dofs.components();
  for (std::size_t p = 0; p < model.owned(); ++p)
    for (int c = 0; c < nc; ++c)
      if (dofs.active(p, c)) most[1] = std::max(most[1], std::abs(net[nc * p + c]));
  r.reactions = wall_reactions(model.walls, model.wall_contacts, r.u, model.layout);
  if (model.part.active()) {
    mpi_max(most, 2);
    for (auto& w : r.reactions) {
      double v[3] = {w.fx, w.fy, w.normal};
      mpi_sum(v, 3);
      w = {v[0], v[1], v[2]};
    }
  }
  r.force_residual = most[0] > 0 ? most[1] / most[0] : 0;
}

std::vector<double> static_load(const Model& model, const DofMap& dofs) {
  auto f = wall_load(model, dofs);
  // A rank's part may touch no loaded wall: the whole model's load decides.
  double f2 = norm(f) * norm(f);
  if (model.part.active()) mpi_sum(&f2, 1);
  if (f2 == 0)
    throw ModelError("nothing loads the model: every prescribed wall displacement is zero and "
                     "there is no gravity");
  return f;
}

} // namespace bdem
