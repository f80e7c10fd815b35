// The datasets behind result.xdmf's grids (io/XdmfGrids.hpp) that the solution's own arrays do not
// give directly: ParaView's XDMF 3 reader needs each array it shows as a dataset of its own.
#include <string>
#include <vector>

#include "io/Hdf5File.hpp"
#include "io/XdmfGrids.hpp"

namespace bdem::hdf5 {
namespace {

/// The component of layout L that is its only rotation, or -1 (points, or more than one).
int sole_rotation(const DofLayout& L) {
  int found = -1;
  for (int c = 0; c < L.components; ++c)
    if (L.is_rotation(c)) {
      if (found >= 0) return -1;
      found = c;
    }
  return found;
}

void write_doubles(hid_t parent, const std::string& path, const std::vector<hsize_t>& dims,
                   const std::vector<double>& values) {
  write_dataset(parent, path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, values.data());
}

/// Vector (x, y, z of the layout's translations, 0 where it has none) and rotation of a full
/// vector, as PREFIX NAME_xyz and PREFIX ROTATION_NAME.
void write_split(hid_t parent, const std::string& prefix, const DofLayout& L, std::size_t n,
                 const double* full, const std::string& vector_name,
                 const std::string& rotation_name) {
  const auto nc = static_cast<std::size_t>(L.components);
  std::vector<double> buffer(3 * n, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    for (int a = 0; a < L.dim && a < 3; ++a)
      if (const int t = L.translation(a); t >= 0)
        buffer[3 * k + static_cast<std::size_t>(a)] = full[nc * k + static_cast<std::size_t>(t)];
  write_doubles(parent, prefix + vector_name, {n, 3}, buffer);
  const int r = sole_rotation(L);
  if (r < 0) return;
  buffer.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    buffer[k] = full[nc * k + static_cast<std::size_t>(r)];
  write_doubles(parent, prefix + rotation_name, {n}, buffer);
}

} // namespace

void write_particle_arrays(hid_t parent, const std::string& prefix, const DofLayout& L,
                           std::size_t n, const std::vector<double>& u,
                           const std::vector<double>* velocity) {
  write_split(parent, prefix, L, n, u.data(), "displacement_xyz", "rotation");
  if (velocity)
    write_split(parent, prefix, L, n, velocity->data(), "velocity_xyz", "angular_velocity");
}

void write_bond_arrays(hid_t parent, const std::string& prefix,
                       const std::vector<BondForce>& forces, bool moment) {
  const std::size_t m = forces.size();
  std::vector<double> buffer(m);
  for (std::size_t b = 0; b < m; ++b)
    buffer[b] = forces[b].normal;
  write_doubles(parent, prefix + "bond_normal_force", {m}, buffer);
  for (std::size_t b = 0; b < m; ++b)
    buffer[b] = forces[b].shear;
  write_doubles(parent, prefix + "bond_shear_force", {m}, buffer);
  if (!moment) return;
  for (std::size_t b = 0; b < m; ++b)
    buffer[b] = forces[b].moment;
  write_doubles(parent, prefix + "bond_moment", {m}, buffer);
}

void write_wall_arrays(hid_t parent, const std::string& prefix, const WallShapes& walls) {
  const std::size_t points = walls.points.size() / 3;
  write_doubles(parent, prefix + "wall_points", {points, 3}, walls.points);
  write_doubles(parent, prefix + "wall_displacement", {points, 3}, walls.displacement);
}

} // namespace bdem::hdf5
