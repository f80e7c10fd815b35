#pragma once
// What each particle of a model carries: how many DOFs, and what each one is (a translation along
// an axis, or a rotation about one). A full vector of a model (displacements, velocities, forces)
// holds `components` values per particle, particle after particle, in this order; the assembly,
// the explicit solver, the outputs and the rigid-body modes all read the layout instead of
// assuming "component 2 is the rotation".
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace bdem {

enum class DofKind : std::uint8_t { translation, rotation };

struct DofLayout {
  int dim = 2;                        ///< space dimension of the particles' coordinates
  int components = 3;                 ///< DOFs per particle
  std::array<DofKind, 6> kind{};      ///< of component c
  std::array<std::uint8_t, 6> axis{}; ///< along (translation) or about (rotation; 2D: z = 2)
  std::array<const char*, 6> name{};  ///< for outputs and messages: "ux", "uy", "theta"

  /// 2D disks (Sec. 2.1): ux, uy, theta.
  static DofLayout disk2d();
  /// 2D points: ux, uy (a central-force lattice).
  static DofLayout point2d();
  /// 3D points: ux, uy, uz (the 3D distinct lattice spring model, Sec. 2.3): no rotations.
  static DofLayout point3d();

  int count(DofKind k) const;
  /// The component of the translation along `axis` (0 x, 1 y, 2 z), or -1 when it has none.
  int translation(int axis) const;
  bool is_rotation(int c) const { return kind[static_cast<std::size_t>(c)] == DofKind::rotation; }
  /// The bit mask of every component.
  std::uint8_t all() const { return static_cast<std::uint8_t>((1u << components) - 1u); }
  bool same_as(const DofLayout& o) const;
};

/// The rigid-body motions of n particles at coordinates xyz[axis][p] (dim arrays) in layout L,
/// as full vectors (L.components values per particle): the dim translations, then the rotations
/// about the centroid (one in 2D, about z; three in 3D). A rotation about axis a moves particle p
/// by e_a x (x_p - c) and turns each of its rotational DOFs about a by 1. 2D: 3 modes with or
/// without rotational DOFs (xyz[2] is not read and may be null); 3D: 6 (xyz[2] is the z array).
std::vector<std::vector<double>>
rigid_body_modes(const DofLayout& L, const std::array<const double*, 3>& xyz, std::size_t n);

} // namespace bdem
