#include "interactions/law_registry.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace bdem {

// The registered laws, one line each: X(name) for the style name_style() that the law's own file
// (interactions/name.cpp) defines. The first is the default (BondLawParams::name).
// clang-format off
#define BDEM_BOND_LAWS(X) \
  X(bonded_disk)          \
  X(central)              \
  X(dlsm)
// clang-format on

#define BDEM_DECLARE_STYLE(law) const BondLawStyle& law##_style();
BDEM_BOND_LAWS(BDEM_DECLARE_STYLE)
#undef BDEM_DECLARE_STYLE

namespace {
const std::vector<const BondLawStyle*>& styles() {
#define BDEM_LIST_STYLE(law) &law##_style(),
  static const std::vector<const BondLawStyle*> all = {BDEM_BOND_LAWS(BDEM_LIST_STYLE)};
#undef BDEM_LIST_STYLE
  return all;
}
} // namespace

const BondLawStyle& bond_law_style(const std::string& name) {
  for (const BondLawStyle* s : styles())
    if (name == s->name) return *s;
  std::string known;
  for (const BondLawStyle* s : styles())
    known += (known.empty() ? "\"" : ", \"") + std::string(s->name) + "\"";
  throw std::invalid_argument("bonds.law: unknown law \"" + name + "\" (registered: " + known +
                              ")");
}

std::vector<std::string> bond_law_names() {
  std::vector<std::string> names;
  for (const BondLawStyle* s : styles())
    names.emplace_back(s->name);
  return names;
}

std::unique_ptr<BondInteraction> model_bonds(const Model& m) {
  return bond_law_style(m.law.name).bonds(m);
}

std::unique_ptr<DynamicBonds> model_bond_dynamics(const Model& m) {
  return bond_law_style(m.law.name).dynamics(m);
}

std::string bonded_disk_keys_set(const BondLawParams& p) {
  std::string keys;
  const auto add = [&keys](const char* key) {
    if (!keys.empty()) keys += ", ";
    keys += key;
  };
  if (p.dwr != 0) add("bonds.dwr");
  if (p.lever != ShearLever::MidGap) add("bonds.shear_lever");
  if (p.tensile_strength < INFINITY) add("bonds.tensile_strength");
  if (p.cohesion < INFINITY) add("bonds.cohesion");
  if (p.friction_angle != 0) add("bonds.friction_angle");
  return keys;
}

} // namespace bdem
