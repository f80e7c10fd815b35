#pragma once
// A case's packing and its bond network with their law, before any test sets walls on them: as
// a whole model, through a cache that consecutive solves share, or, under mpirun, as this rank's
// part built by parts.
#include <optional>
#include <string>
#include <tuple>

#include "io/CaseFile.hpp"
#include "model/Model.hpp"

namespace bdem {

/// The packing and bond network of the last case prepared, kept so that a sweep over values that
/// leave them unchanged (stiffness, dWR, wall load) neither regenerates the packing nor re-forms
/// the bonds; a CN sweep regenerates only the bonds.
struct GeometryCache {
  std::optional<PackingConfig> packing_key;
  Particles packing; ///< as built, before rattlers are removed
  std::optional<PackingConfig> piece_key;
  PackingPiece piece; ///< under mpirun: this rank's share of the packing, as built
  std::optional<std::tuple<double, std::optional<double>, std::string, std::string>> network_key;
  Model network; ///< particles, bonds, bond_gap, rattlers_removed
  int packings_built = 0, networks_formed = 0;
  double seconds = 0; ///< spent building packings and forming networks
};

/// The packing and its bonds with their law (no test yet), through the cache when given.
Model build_network(const CaseConfig& c, GeometryCache* cache, double& t_packing, double& t_bonds);

/// Collective: this rank's part of the same network, built by parts (no rank forms the whole
/// network): a packing that makes its parts with their bonds (PackingStyle::lattice_part) makes
/// them, any other is built as pieces spread over the ranks (through the cache) and each rank's
/// block bonded; rattlers are removed over all ranks. Removing floppy particles needs the whole
/// model's factor: such a case takes build_network and is cut afterwards.
Model network_by_parts(const CaseConfig& c, GeometryCache* cache, double& t_packing,
                       double& t_bonds);

} // namespace bdem
