#pragma once
// Packings registered by name (packing.type picks one), as LAMMPS registers its styles: each
// style is a class in its own file under drivers/packings/ and one line of drivers/registry.cpp.
// A style builds the packing from the case's keys (whole, or a rank's piece), says what the keys
// tell before building (its particle count, its mean diameter) and what makes it again.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/CaseFile.hpp"
#include "model/Model.hpp"
#include "parallel/Exchange.hpp"

namespace bdem {

class PackingStyle {
public:
  virtual ~PackingStyle() = default;
  /// Its packing.type.
  virtual std::string name() const = 0;
  /// The whole packing; bad keys are a CaseError naming them. `rows`: the case's rows().
  virtual Particles build(const PackingConfig& p, int rows) const = 0;
  /// Collective: this rank's share of the same packing, never the whole on one rank where the
  /// style can avoid it (a random packing relaxed by all the ranks together, a file read by
  /// parts).
  virtual PackingPiece build_piece(const PackingConfig& p, int rows, Exchange& ex) const = 0;
  /// About how many particles the keys make, for the memory check before building; 0 when only
  /// building tells (a file's disks are counted once read).
  virtual double particle_estimate(const PackingConfig& p, int rows) const = 0;
  /// What sets that count, for the memory check's refusal ("packing.N, packing.rows").
  virtual std::string size_keys() const = 0;
  /// The mean disk diameter the keys give (the memory estimate's bond count); 0 when only
  /// building tells.
  virtual double mean_diameter(const PackingConfig& p) const = 0;
  /// The height of row floor(rows/2) (the UCS's measuring points A and B lie on it) for a
  /// packing in rows; NaN for one without (A and B are then the disks nearest the midpoints of
  /// the sides).
  virtual double middle_row_y(const PackingConfig& p, int rows) const;
  /// Under mpirun: rank `rank` of `ranks`'s part with its bonds at `gap`, made without the whole
  /// packing (a lattice); none when the style has no such construction (its pieces are bonded).
  virtual std::optional<Model> part_with_bonds(const PackingConfig& p, int rows, double gap,
                                               int rank, int ranks) const;
  /// 2 for disks in the plane, 3 for spheres (the cubic lattice): a law's layout must agree; 0
  /// for either (a file's rows), the law's then.
  virtual int dim() const { return 2; }
  /// A lattice whose bonds are its own (the cubic one's face and edge neighbours), not Eq. 12's
  /// at a gap: those bonds; none for a packing bonded by Eq. 12 (every 2D one).
  virtual std::optional<Bonds> own_bonds(const PackingConfig& p) const;
  /// Adds to a summary's `parameters` what makes the packing again beyond its size and
  /// diameters (a random packing's seed); nothing by default.
  virtual void describe(const PackingConfig& p, nlohmann::json& parameters) const;
};

/// Every registered packing, in registration order (drivers/registry.cpp).
const std::vector<const PackingStyle*>& packing_styles();
/// The packing named `name`; a CaseError listing the registered names when there is none.
const PackingStyle& find_packing(const std::string& name);

} // namespace bdem
