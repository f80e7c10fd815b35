#pragma once
// Runs the punch test (test.type = "punch") statically: the model from the case's parts, the
// punch and its supports, one solve; writes DIR/result.h5, result.xdmf and summary.json.
#include <nlohmann/json.hpp>
#include <string>

#include "drivers/PunchTest.hpp"
#include "drivers/run_case.hpp"

namespace bdem {

/// The punch the case describes on this model (width default: a fifth of the specimen's).
PunchTest make_punch_test(const CaseConfig& c, const Model& m);

/// A 3D case's punch (the DLSM block, Sec. 3.3.2) runs in plane strain on one process: a
/// CaseError naming test.plane, bonds.floppy or mpirun otherwise.
void refuse_punch_3d(const CaseConfig& c);

struct PunchRun {
  Model model;
  StaticResult result;
  PunchMeasures measures;
  double xa = 0, xb = 0; ///< the punch's extent in x
  int pinned_particle = -1;
  nlohmann::json summary;
};

/// Under mpirun with `distribute` the model is cut after the walls and pins are set on it, and
/// run.model is this rank's part (the summary speaks for the whole); `compare`, which reads the
/// whole displacement field, passes false.
PunchRun run_punch_case(const CaseConfig& c, const std::string& out_dir,
                        StaticSession* session = nullptr, bool distribute = true);

} // namespace bdem
