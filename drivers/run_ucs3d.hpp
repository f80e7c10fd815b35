#pragma once
// The UCS of a 3D model run statically (test.type = "ucs" on packing.type = "cubic"): the
// lattice and its DLSM bonds, the platens and pins of drivers/Ucs3dTest, one solve, Eq. 29-30
// and the interior's strain fit beside the affine theory (Eq. 21-23); writes DIR/result.h5,
// DIR/result.xdmf (3D coordinates and displacements) and DIR/summary.json.
#include <nlohmann/json.hpp>
#include <string>

#include "io/CaseFile.hpp"

namespace bdem {

/// Summary of the solve; outputs into out_dir unless it is empty.
nlohmann::json run_ucs3d_static(const CaseConfig& c, const std::string& out_dir);
/// What `bdem static` prints of that summary.
std::string ucs3d_report(const CaseConfig& c, const nlohmann::json& summary);

} // namespace bdem
