#include "model/DofLayout.hpp"

#include <cstring>

namespace bdem {

DofLayout DofLayout::disk2d() {
  DofLayout L;
  L.dim = 2;
  L.components = 3;
  L.kind = {DofKind::translation, DofKind::translation, DofKind::rotation};
  L.axis = {0, 1, 2};
  L.name = {"ux", "uy", "theta"};
  return L;
}

DofLayout DofLayout::point2d() {
  DofLayout L;
  L.dim = 2;
  L.components = 2;
  L.kind = {DofKind::translation, DofKind::translation};
  L.axis = {0, 1};
  L.name = {"ux", "uy"};
  return L;
}

DofLayout DofLayout::point3d() {
  DofLayout L;
  L.dim = 3;
  L.components = 3;
  L.kind = {DofKind::translation, DofKind::translation, DofKind::translation};
  L.axis = {0, 1, 2};
  L.name = {"ux", "uy", "uz"};
  return L;
}

int DofLayout::count(DofKind k) const {
  int n = 0;
  for (int c = 0; c < components; ++c)
    n += kind[static_cast<std::size_t>(c)] == k;
  return n;
}

int DofLayout::translation(int a) const {
  for (int c = 0; c < components; ++c)
    if (kind[static_cast<std::size_t>(c)] == DofKind::translation &&
        axis[static_cast<std::size_t>(c)] == a)
      return c;
  return -1;
}

bool DofLayout::same_as(const DofLayout& o) const {
  if (dim != o.dim || components != o.components) return false;
  for (std::size_t c = 0; c < static_cast<std::size_t>(components); ++c)
    if (kind[c] != o.kind[c] || axis[c] != o.axis[c] || std::strcmp(name[c], o.name[c]) != 0)
      return false;
  return true;
}

std::vector<std::vector<double>>
rigid_body_modes(const DofLayout& L, const std::array<const double*, 3>& xyz, std::size_t n) {
  const auto nc = static_cast<std::size_t>(L.components);
  double c[3] = {0, 0, 0};
  for (int a = 0; a < L.dim; ++a) {
    for (std::size_t p = 0; p < n; ++p)
      c[a] += xyz[a][p];
    if (n) c[a] /= static_cast<double>(n);
  }
  std::vector<std::vector<double>> modes;
  for (int a = 0; a < L.dim; ++a) { // translation along a
    std::vector<double> m(nc * n, 0.0);
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t k = 0; k < nc; ++k)
        if (L.kind[k] == DofKind::translation && L.axis[k] == a) m[nc * p + k] = 1;
    modes.push_back(std::move(m));
  }
  // Rotations about the axes a 2D (z only) or 3D (x, y, z) rotation has.
  for (int a = L.dim == 2 ? 2 : 0; a < 3; ++a) {
    std::vector<double> m(nc * n, 0.0);
    for (std::size_t p = 0; p < n; ++p) {
      double r[3] = {0, 0, 0};
      for (int b = 0; b < L.dim; ++b)
        r[b] = xyz[b][p] - c[b];
      // e_a x r
      const double w[3] = {a == 1   ? r[2]
                           : a == 2 ? -r[1]
                                    : 0.0,
                           a == 0   ? -r[2]
                           : a == 2 ? r[0]
                                    : 0.0,
                           a == 0   ? r[1]
                           : a == 1 ? -r[0]
                                    : 0.0};
      for (std::size_t k = 0; k < nc; ++k) {
        if (L.kind[k] == DofKind::translation) m[nc * p + k] = w[L.axis[k]];
        if (L.kind[k] == DofKind::rotation && L.axis[k] == a) m[nc * p + k] = 1;
      }
    }
    modes.push_back(std::move(m));
  }
  return modes;
}

} // namespace bdem
