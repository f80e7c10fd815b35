#pragma once
// The checks of a case across keys, after each key has passed its own (io/CaseReader.cpp).
#include <string>

#include "io/CaseFile.hpp"

namespace bdem {

/// Refuses (CaseError naming `origin` and the keys) a case whose keys do not fit together, and
/// makes a relative packing.file relative to the case file's folder.
void check_case(CaseConfig& c, const std::string& origin);

} // namespace bdem
