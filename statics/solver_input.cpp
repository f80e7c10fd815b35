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
// its rotation is moved to the whole model's centroid (the owned particles summed over the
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
    if (L.dim != 2)
      throw std::invalid_argument("rigid_modes: a rank's part of a 3D model is not supported yet");
    double here[2] = {0, 0}, whole[3] = {0, 0, 0};
    for (std::size_t p = 0; p < n; ++p)
      here[0] += P.x[p], here[1] += P.y[p];
    for (std::size_t p = 0; p < model.owned(); ++p)
      whole[0] += P.x[p], whole[1] += P.y[p], whole[2] += 1;
    mpi_sum(whole, 3);
    // e_z x (c_here - c_whole), added along the translations (modes 0 and 1).
    const double dx = (n ? here[0] / static_cast<double>(n) : 0) -
                      (whole[2] > 0 ? whole[0] / whole[2] : 0),
                 dy = (n ? here[1] / static_cast<double>(n) : 0) -
                      (whole[2] > 0 ? whole[1] / whole[2] : 0);
    const std::size_t nc = static_cast<std::size_t>(L.components);
    for (std::size_t i = 0; i < nc * n; ++i)
      full[2][i] += -dy * full[0][i] + dx * full[1][i];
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
