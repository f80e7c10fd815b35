#pragma once
// Assembles a Model from a case's named parts: the packing, the bonds (Eq. 12) and their law.
// Walls and loads belong to the test (cases/UcsTest) and are added by it.
#include "io/CaseFile.hpp"
#include "model/Model.hpp"

namespace bdem {

Particles build_packing(const PackingConfig& p, int rows);
BondLawParams bond_law_params(const BondsConfig& b);
Model build_model(const CaseConfig& c);

} // namespace bdem
