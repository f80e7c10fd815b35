// packing.type = "random": disks of radii uniform in [rmin, rmax] in a width x height box at a
// solid fraction, relaxed (model/RandomPacking); the same seed gives the same packing, on any
// number of ranks.
#include <numbers>
#include <stdexcept>

#include "drivers/packings/PackingStyle.hpp"
#include "model/RandomPacking.hpp"

namespace bdem {
namespace {

// A random packing's errors come from these keys together.
constexpr const char* kRandomKeys =
    "packing.width, packing.height, packing.rmin, packing.rmax, packing.fraction";

RandomPacking random(const PackingConfig& p) {
  RandomPacking r;
  r.width = p.width;
  r.height = p.height;
  r.rmin = p.rmin;
  r.rmax = p.rmax;
  r.seed = static_cast<std::uint64_t>(p.seed);
  r.density = p.density;
  r.fraction = p.fraction;
  return r;
}

class Random final : public PackingStyle {
public:
  std::string name() const override { return "random"; }
  Particles build(const PackingConfig& p, int) const override {
    try {
      return random(p).build();
    } catch (const std::invalid_argument& e) {
      throw CaseError(std::string(kRandomKeys) + ": " + e.what());
    }
  }
  PackingPiece build_piece(const PackingConfig& p, int, Exchange& ex) const override {
    try {
      return random(p).build_piece(ex);
    } catch (const std::invalid_argument& e) {
      throw CaseError(std::string(kRandomKeys) + ": " + e.what());
    }
  }
  double particle_estimate(const PackingConfig& p, int) const override {
    const double mean_r2 = (p.rmin * p.rmin + p.rmin * p.rmax + p.rmax * p.rmax) / 3;
    return p.fraction * p.width * p.height / (std::numbers::pi * mean_r2);
  }
  std::string size_keys() const override { return "packing (random box)"; }
  double mean_diameter(const PackingConfig& p) const override { return p.rmin + p.rmax; }
  void describe(const PackingConfig& p, nlohmann::json& parameters) const override {
    parameters["seed"] = p.seed; // what makes the packing again
  }
};

} // namespace

const PackingStyle& random_packing_style() {
  static const Random style;
  return style;
}

} // namespace bdem
