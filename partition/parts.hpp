#pragma once
// Cutting a model into the ranks' parts (model/Partition.hpp says what a part holds), and the
// collective steps that build a part without the whole model ever existing on one rank.
#include <cstdint>

#include "model/Bonds.hpp"
#include "model/Model.hpp"
#include "model/Partition.hpp"
#include "parallel/Exchange.hpp"

namespace bdem {

/// Rank `rank` of `ranks`'s part of `whole`: the particles along a Hilbert curve (a compact
/// patch per rank for any packing order), the rank-th contiguous run of it owned, then the ghosts
/// in increasing global id. A bond keeps the roles of its ends (i stays i), so the rank owning a
/// bond's i writes that bond (local i < j no longer holds).
Model cut_part(const Model& whole, int rank, int ranks);

/// Rank `rank` of `ranks`'s part of `whole` for a law whose tuples are more than a bond's two
/// particles (the DLSM: a bond with its ends' clouds): it owns `owned_ids` (global ids, listed
/// first in increasing id), and holds as ghosts every particle within `layers` bonds of them
/// (in increasing id) and every bond between two particles it holds, so that the clouds of the
/// particles within layers - 1 bonds are complete. The owned particles' wall contacts only.
/// Partition::halo_layers = layers.
Model cut_part_layers(const Model& whole, const std::vector<std::int32_t>& owned_ids, int layers,
                      int rank, int ranks);

/// The particles rank `rank` of `ranks` owns when a 3D lattice is cut into slabs of whole
/// lattice planes across its longest axis of centres (the planes: the distinct centre
/// coordinates along it, split into `ranks` runs of equal count), in increasing id. A slab and
/// its halo are then a block of the lattice, whose every particle's bonds span 3D.
/// std::invalid_argument when there are fewer planes than ranks.
std::vector<std::int32_t> lattice_slab(const Particles& p, int rank, int ranks);

struct TrianglePacking;
/// The same for the triangle lattice with bonds where the gap is below `dgap`, built without
/// the whole lattice: rank r of a px x py grid of blocks (rows in bands, x in equal ranges,
/// px py = ranks, blocks as square as the specimen allows) generates its block and a halo one
/// bond long, forms the bonds there and keeps its owned disks (in the whole lattice's id order),
/// the ghosts bonded to them and their bonds, each oriented from the smaller whole id to the
/// larger as find_bonds orients them. Ids are TrianglePacking::build()'s. No walls yet, and the
/// whole bond count is not known without the other ranks (Partition::bonds is this rank's
/// count of bonds whose i it owns; add it up over the ranks).
Model lattice_part(const TrianglePacking& t, double dgap, int rank, int ranks);

/// The same from any packing's particles (the whole packing, held for the moment): blocks of a
/// px x py grid over its disk bounds, owned by centre, a halo of 2 Rmax + dgap; bonds formed on
/// the block and halo only, so the whole bond network never exists. Ids are the indices in
/// `whole`; Partition::bonds is this rank's share, as for lattice_part.
Model particles_part(const Particles& whole, double dgap, int rank, int ranks);

/// Collective: the disk bounds of the whole packing the ranks' pieces make up.
Bounds piece_bounds(const PackingPiece& piece, Exchange& ex);

/// Collective: particles_part for a packing spread over the ranks as pieces. Each disk goes to
/// the rank owning its block and to the ranks whose halo holds it, so the part is the one
/// particles_part cuts from the whole packing, and no rank ever holds the whole.
Model piece_part(const PackingPiece& piece, double dgap, Exchange& ex);

/// Collective: gap_for_contact_number of the packing the ranks' pieces make up (the same answer:
/// the k-th smallest pair gap is found by bisection on its bits, with sums of counts).
GapForContactNumber gap_for_contact_number(const PackingPiece& piece, double target_cn,
                                           Exchange& ex);

/// Rank `rank` of `ranks`'s share of a whole packing: ids [n rank / ranks, n (rank + 1) / ranks).
PackingPiece slice_piece(const Particles& whole, int rank, int ranks);

} // namespace bdem
