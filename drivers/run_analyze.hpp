#pragma once
// `bdem analyze`: the hyper-elastic (affine) elasticity of a case's packing and bonds beside the
// closed forms of Sec. 2.2, without solving anything.
#include <nlohmann/json.hpp>
#include <string>

#include "io/CaseFile.hpp"

namespace bdem {

/// Writes DIR/analysis.json unless out_dir is empty; returns the same JSON.
nlohmann::json run_analyze_case(const CaseConfig& c, const std::string& out_dir);

} // namespace bdem
