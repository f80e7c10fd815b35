#include "statics/solver_input.hpp"

#include <algorithm>
#include <cstring>
#include <memory>
#include <sstream>

#include "assembly/BlockRows.hpp"
#include "assembly/rigid_body_modes.hpp"
#include "model/spatial_order.hpp"
#include "parallel/petsc_runtime.hpp"

namespace bdem {
namespace {

int components(const DofMap& dofs) {
  return dofs.rotations() ? 3 : 2;
}

// The rigid-body modes about the centroid of the whole model's particles (a part's owned ones
// summed over the ranks, so every rank turns about the same point).
std::vector<std::vector<double>> modes_about_centroid(const Model& model, const DofMap& dofs) {
  double c[3] = {0, 0, 0};
  for (std::size_t p = 0; p < model.owned(); ++p)
    c[0] += model.particles.x[p], c[1] += model.particles.y[p], c[2] += 1;
  if (model.part.active()) mpi_sum(c, 3);
  const double xc = c[2] > 0 ? c[0] / c[2] : 0, yc = c[2] > 0 ? c[1] / c[2] : 0;
  return rigid_body_modes(model.particles.x, model.particles.y, dofs, components(dofs), xc, yc);
}

} // namespace

BlockSystem block_system(const Model& model, const DofMap& dofs) {
  BlockSystem s;
  s.rows = std::make_unique<BlockRowAssembler>(model, dofs);
  s.distribution = model.part.active()
                       ? BlockDistribution::parts(model.part.owned, model.part.global_id)
                       : BlockDistribution::whole(hilbert_order(model.particles));
  s.near_null_space = modes_about_centroid(model, dofs);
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
    mix((dofs.active(p, 0) ? 1 : 0) | (dofs.active(p, 1) ? 2 : 0) | (dofs.active(p, 2) ? 4 : 0));
  }
  mix(m.bonds.size());
  for (std::size_t b = 0; b < m.bonds.size(); ++b)
    mix((static_cast<std::uint64_t>(m.bonds.i[b]) << 32) |
        static_cast<std::uint32_t>(m.bonds.j[b]));
  for (const auto& c : m.wall_contacts)
    mix((static_cast<std::uint64_t>(c.wall) << 32) | static_cast<std::uint32_t>(c.particle));
  mix(dofs.rotations());
  // A part's blocks are named by their ids in the whole model.
  mix(m.part.owned);
  for (std::int64_t id : m.part.global_id)
    mix(static_cast<std::uint64_t>(id));
  return h;
}

UnknownLayout unknown_layout(const Model& model, const DofMap& dofs) {
  UnknownLayout l;
  l.block_size = components(dofs);
  l.component.resize(dofs.size());
  for (std::size_t p = 0; p < dofs.particles(); ++p)
    for (int c = 0; c < l.block_size; ++c)
      if (const long i = dofs.index(p, c); i >= 0) l.component[i] = static_cast<std::int8_t>(c);
  l.near_null_space = modes_about_centroid(model, dofs);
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
