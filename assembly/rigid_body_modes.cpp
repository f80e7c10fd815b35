#include "assembly/rigid_body_modes.hpp"

#include <stdexcept>

namespace bdem {

std::vector<std::vector<double>> rigid_body_modes(const std::vector<double>& x,
                                                  const std::vector<double>& y, const DofMap& dofs,
                                                  int components, double xc, double yc) {
  if (x.size() < dofs.particles() || y.size() < dofs.particles() || components < 2 ||
      components > 3)
    throw std::invalid_argument("rigid_body_modes: coordinates or components do not fit the DOFs");
  std::vector<std::vector<double>> modes(3, std::vector<double>(dofs.size(), 0.0));
  for (std::size_t p = 0; p < dofs.particles(); ++p) {
    const double dx = x[p] - xc, dy = y[p] - yc;
    for (int c = 0; c < components; ++c) {
      const long i = dofs.index(p, c);
      if (i < 0) continue;
      if (c == 0)
        modes[0][i] = 1, modes[2][i] = -dy;
      else if (c == 1)
        modes[1][i] = 1, modes[2][i] = dx;
      else
        modes[2][i] = 1;
    }
  }
  return modes;
}

} // namespace bdem
