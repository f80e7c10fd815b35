// packing.type = "file": the disks of a CSV (x, y, r per line) or a result.h5 (io/FilePacking),
// read whole or, under mpirun, by parts.
#include "drivers/packings/PackingStyle.hpp"
#include "io/FilePacking.hpp"

namespace bdem {
namespace {

class File final : public PackingStyle {
public:
  std::string name() const override { return "file"; }
  Particles build(const PackingConfig& p, int) const override {
    require_regular_file(p.file, "packing file (packing.file)");
    try {
      return read_packing_file(p.file, p.density);
    } catch (const PackingFileError& e) {
      throw CaseError(e.what());
    }
  }
  PackingPiece build_piece(const PackingConfig& p, int, Exchange& ex) const override {
    require_regular_file(p.file, "packing file (packing.file)");
    try {
      return read_packing_piece(p.file, p.density, ex);
    } catch (const PackingFileError& e) {
      throw CaseError(e.what());
    }
  }
  // A file's disks are counted, and their diameters known, once read.
  double particle_estimate(const PackingConfig&, int) const override { return 0; }
  std::string size_keys() const override { return "packing.file"; }
  // Disks (x, y, r rows) or spheres (x, y, z, r): the case's law says which it must hold.
  int dim() const override { return 0; }
  double mean_diameter(const PackingConfig&) const override { return 0; }
};

} // namespace

const PackingStyle& file_packing_style() {
  static const File style;
  return style;
}

} // namespace bdem
