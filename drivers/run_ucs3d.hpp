#pragma once
// The UCS of a 3D model run statically (test.type = "ucs" on packing.type = "cubic"): the
// lattice and its DLSM bonds, the platens and pins of drivers/Ucs3dTest, one solve, Eq. 29-30
// and the interior's strain fit beside the affine theory (Eq. 21-23); writes DIR/result.h5,
// DIR/result.xdmf (3D coordinates and displacements) and DIR/summary.json.
#include <nlohmann/json.hpp>
#include <string>

#include "assembly/DofMap.hpp"
#include "drivers/Ucs3dTest.hpp"
#include "io/CaseFile.hpp"
#include "model/Model.hpp"

namespace bdem {

/// What the static and explicit runs share: the lattice with the platens, the test, and its
/// unknowns (the same pins in both). Refuses bonds.floppy other than "error", and under mpirun
/// what runs on one process only (refuse_ucs3d_under_mpirun).
struct PreparedUcs3d {
  Model model;
  Ucs3dTest test;
  DofMap dofs;
  double packing_seconds = 0, bonds_seconds = 0;
};
PreparedUcs3d prepare_ucs3d(const CaseConfig& c);
/// summary.json's model, parameters and readings (Eq. 29-30, the fit, the 3D constants and the
/// affine theory), as both solvers report them.
nlohmann::json describe_ucs3d(const CaseConfig& c, const PreparedUcs3d& prep,
                              const Ucs3dMeasures& u);
/// ResultError when the pressed block (without gravity) does not push back.
void check_ucs3d_reading(const CaseConfig& c, const Ucs3dMeasures& u);
/// The readings' lines of the reports (nu ... top-platen force).
std::string ucs3d_readings_report(const CaseConfig& c, const nlohmann::json& summary);

/// Summary of the solve; outputs into out_dir unless it is empty.
nlohmann::json run_ucs3d_static(const CaseConfig& c, const std::string& out_dir);
/// The same solve with its displacements (ux, uy, uz per particle) and readings.
struct Ucs3dStaticRun {
  std::vector<double> u;
  Ucs3dMeasures measures;
  nlohmann::json summary;
};
Ucs3dStaticRun run_ucs3d_static_solve(const CaseConfig& c, const std::string& out_dir);
/// What `bdem static` prints of that summary.
std::string ucs3d_report(const CaseConfig& c, const nlohmann::json& summary);

} // namespace bdem
