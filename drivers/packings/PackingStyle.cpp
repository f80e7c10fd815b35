#include "drivers/packings/PackingStyle.hpp"

#include <cmath>

namespace bdem {

double PackingStyle::middle_row_y(const PackingConfig&, int) const {
  return std::nan("");
}

std::optional<Model> PackingStyle::part_with_bonds(const PackingConfig&, int, double, int,
                                                   int) const {
  return std::nullopt;
}

std::optional<Bonds> PackingStyle::own_bonds(const PackingConfig&) const {
  return std::nullopt;
}

void PackingStyle::describe(const PackingConfig&, nlohmann::json&) const {}

const PackingStyle& find_packing(const std::string& name) {
  std::string names;
  for (const PackingStyle* s : packing_styles()) {
    if (s->name() == name) return *s;
    names += (names.empty() ? "" : ", ") + s->name();
  }
  throw CaseError("packing.type: '" + name + "' is not one of: " + names);
}

} // namespace bdem
