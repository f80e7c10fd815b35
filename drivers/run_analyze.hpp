#pragma once
// `bdem analyze`: the hyper-elastic (affine) elasticity of a case's packing and bonds beside the
// closed forms of Sec. 2.2, without solving anything.
#include <nlohmann/json.hpp>
#include <string>

#include "io/CaseFile.hpp"

namespace bdem {

/// Writes DIR/analysis.json unless out_dir is empty; returns the same JSON. A 3D case (the
/// cubic lattice) gives the 6 x 6 tensor of Eq. 17 over its bonds and Eq. 20-23 (`dimension` 3).
nlohmann::json run_analyze_case(const CaseConfig& c, const std::string& out_dir);
/// What `bdem analyze` prints of a 3D case's analysis.
std::string analyze_3d_report(const CaseConfig& c, const nlohmann::json& analysis);

} // namespace bdem
