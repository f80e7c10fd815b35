#pragma once
// `bdem compare`: the particle model against continuum elasticity on the same domain. The UCS of
// the same packing and bonds gives nu and E (Eq. 29-30; Eq. 31-32 for plane strain); the FEM
// solves the case's boundary value problem with those constants; the static solver solves it with
// the particles; both are sampled along measure lines and compared.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/CaseFile.hpp"

namespace bdem {

struct LineSample {
  double s = 0, x = 0, y = 0;              ///< position along the line, particle centre
  double dem_ux = 0, dem_uy = 0;           ///< particle displacement (rigid shift removed)
  double fem_ux = 0, fem_uy = 0;           ///< FEM at the centre
  double fem_fine_ux = 0, fem_fine_uy = 0; ///< FEM on the mesh of half the element size
};

struct MeasureLine {
  std::string name; ///< "y=1000" style, as given or made from the default
  char axis = 'y';  ///< 'y': horizontal line at y = value; 'x': vertical at x = value
  double value = 0;
  std::vector<LineSample> samples;
  double rel_l2_ux = 0, rel_l2_uy = 0;         ///< ||DEM - FEM|| / ||FEM|| on the line
  double refinement_ux = 0, refinement_uy = 0; ///< ||FEM(h) - FEM(h/2)|| / ||FEM(h/2)||
};

struct Comparison {
  std::vector<MeasureLine> lines;
  double nu = 0, E = 0;         ///< from the UCS (plane stress readings, Eq. 29-30)
  double fem_nu = 0, fem_E = 0; ///< what the FEM used (Eq. 31-32 for plane strain)
  double dem_punch_force = 0, fem_punch_force = 0;
  double rigid_shift_x = 0; ///< mean DEM - FEM ux removed (the two pin different points)
  nlohmann::json summary;
};

/// Runs the comparison for a punch case; writes DIR/lines/*.csv, DIR/summary.json and the
/// particle solution (result.h5, result.xdmf) unless out_dir is empty.
Comparison run_compare(const CaseConfig& c, const std::string& out_dir);

} // namespace bdem
