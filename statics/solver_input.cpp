#include "statics/solver_input.hpp"

#include <algorithm>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "assembly/BlockRows.hpp"
#include "model/DofLayout.hpp"
#include "model/spatial_order.hpp"
#include "parallel/petsc_runtime.hpp"

namespace bdem {
namespace {

// The rigid-body modes (model/DofLayout: built there, in one place) in the unknowns. They turn
// about the centroid of the particles given; a rank's part holds only some of the model's, so
// its rotations are moved to the whole model's centroid (the owned particles summed over the
// ranks): a rotation about another point is the same rotation plus a translation, and every rank
// must hand over the same modes.
std::vector<std::vector<double>> rigid_modes(const Model& model, const DofMap& dofs) {
  // The model's layout (the DofMap's); eliminated and pinned components are no unknowns.
  const DofLayout& L = dofs.layout();
  const Particles& P = model.particles;
  const std::size_t n = P.size();
  // A 2D model's z is empty (and rigid_body_modes reads no z in 2D); a 3D one gets 6 modes.
  auto full = rigid_body_modes(L, {P.x.data(), P.y.data(), P.is_3d() ? P.z.data() : nullptr}, n);
  if (model.part.active()) {
    const int dim = L.dim;
    const double* xyz[3] = {P.x.data(), P.y.data(), dim == 3 ? P.z.data() : nullptr};
    double here[3] = {0, 0, 0}, whole[4] = {0, 0, 0, 0}; // whole: sums, then the count
    for (std::size_t p = 0; p < n; ++p)
      for (int a = 0; a < dim; ++a)
        here[a] += xyz[a][p];
    for (std::size_t p = 0; p < model.owned(); ++p) {
      for (int a = 0; a < dim; ++a)
        whole[a] += xyz[a][p];
      whole[dim] += 1;
    }
    mpi_sum(whole, dim + 1);
    double d[3] = {0, 0, 0}; // c_here - c_whole
    for (int a = 0; a < dim; ++a)
      d[a] =
          (n ? here[a] / static_cast<double>(n) : 0) - (whole[dim] > 0 ? whole[a] / whole[dim] : 0);
    // A rotation about axis a (mode dim + a - first axis) gains e_a x (c_here - c_whole) along
    // the translations (modes 0 .. dim - 1): about z only in 2D, about x, y, z in 3D.
    const std::size_t nc = static_cast<std::size_t>(L.components);
    for (int a = dim == 2 ? 2 : 0; a < 3; ++a) {
      const double w[3] = {a == 1   ? d[2]
                           : a == 2 ? -d[1]
                                    : 0.0,
                           a == 0   ? -d[2]
                           : a == 2 ? d[0]
                                    : 0.0,
                           a == 0   ? d[1]
                           : a == 1 ? -d[0]
                                    : 0.0};
      std::vector<double>& rot = full[static_cast<std::size_t>(dim + a - (dim == 2 ? 2 : 0))];
      if (dim == 2) {
        for (std::size_t i = 0; i < nc * n; ++i)
          rot[i] += w[0] * full[0][i] + w[1] * full[1][i];
      } else {
        for (std::size_t i = 0; i < nc * n; ++i)
          rot[i] += w[0] * full[0][i] + w[1] * full[1][i] + w[2] * full[2][i];
      }
    }
  }
  std::vector<std::vector<double>> modes;
  for (const auto& m : full)
    modes.push_back(dofs.restrict_to_unknowns(m));
  return modes;
}
} // namespace

BlockSystem block_system(const Model& model, const DofMap& dofs) {
  return block_system(model, dofs, std::make_unique<BlockRowAssembler>(model, dofs));
}

BlockSystem block_system(const Model& model, const DofMap& dofs,
                         std::unique_ptr<const BlockRowSource> rows) {
  BlockSystem s;
  s.rows = std::move(rows);
  s.distribution = model.part.active()
                       ? BlockDistribution::parts(model.part.owned, model.part.global_id)
                       : BlockDistribution::whole(hilbert_order(model.particles));
  s.near_null_space = rigid_modes(model, dofs);
  s.structure_key = structure_key(model, dofs);
  return s;
}

std::uint64_t structure_key(const Model& m, const DofMap& dofs) {
  std::uint64_t h = 1469598103934665603ull; // FNV-1a
  const auto mix = [&h](std::uint64_t v) {
    for (int k = 0; k < 8; ++k, v >>= 8)
      h = (h ^ (v & 0xff)) * 1099511628211ull;
  };
  const auto mixd = [&mix](double d) {
    std::uint64_t v = 0;
    std::memcpy(&v, &d, sizeof v);
    mix(v);
  };
  mix(m.particles.size());
  for (std::size_t p = 0; p < m.particles.size(); ++p) {
    mixd(m.particles.x[p]), mixd(m.particles.y[p]);
    if (m.particles.is_3d()) mixd(m.particles.z[p]); // a 2D model's key is what it was
    mix((dofs.active(p, 0) ? 1 : 0) | (dofs.active(p, 1) ? 2 : 0) | (dofs.active(p, 2) ? 4 : 0));
  }
  mix(m.bonds.size());
  for (std::size_t b = 0; b < m.bonds.size(); ++b)
    mix((static_cast<std::uint64_t>(m.bonds.i[b]) << 32) |
        static_cast<std::uint32_t>(m.bonds.j[b]));
  for (const auto& c : m.wall_contacts)
    mix((static_cast<std::uint64_t>(c.wall) << 32) | static_cast<std::uint32_t>(c.particle));
  mix(static_cast<std::uint64_t>(dofs.components()) << 8 | dofs.unknown_components());
  // A part's blocks are named by their ids in the whole model.
  mix(m.part.owned);
  for (std::int64_t id : m.part.global_id)
    mix(static_cast<std::uint64_t>(id));
  return h;
}

UnknownLayout unknown_layout(const Model& model, const DofMap& dofs) {
  UnknownLayout l;
  l.block_size = dofs.block_size();
  l.component.resize(dofs.size());
  for (std::size_t p = 0; p < dofs.particles(); ++p)
    for (int c = 0; c < l.block_size; ++c)
      if (const long i = dofs.index(p, c); i >= 0) l.component[i] = static_cast<std::int8_t>(c);
  l.near_null_space = rigid_modes(model, dofs);
  return l;
}

std::string describe_mechanism(const std::vector<long>& particles, std::size_t max_ids) {
  std::ostringstream s;
  s << particles.size() << (particles.size() == 1 ? " particle moves" : " particles move")
    << " without deforming any bond or wall spring (floating or floppy); first ids:";
  for (std::size_t k = 0; k < std::min(max_ids, particles.size()); ++k)
    s << (k ? ", " : " ") << particles[k];
  if (particles.size() > max_ids) s << ", ...";
  return s.str();
}

} // namespace bdem
