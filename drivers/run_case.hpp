#pragma once
// The UCS run statically (test.type = "ucs"): the model from the case's parts, the test's walls
// and pins, one solve, the measures of Sec. 3.1.1; writes DIR/result.h5, DIR/result.xdmf and
// DIR/summary.json. And what the UCS's other commands (explicit, crosscheck, sweep, calibrate,
// compare's constants) take from it.
#include <nlohmann/json.hpp>
#include <string>

#include "drivers/UcsTest.hpp"
#include "drivers/network.hpp"
#include "drivers/static_session.hpp"
#include "drivers/wall_clock.hpp"
#include "io/CaseFile.hpp"
#include "model/Model.hpp"
#include "statics/StaticSolve.hpp"

namespace bdem {

struct StaticRun {
  Model model;
  StaticResult result;
  UcsPoints points{};
  UcsMeasures measures;
  nlohmann::json summary;
};

/// The parts both solvers share: the model with the test's walls, the test, and its unknowns
/// (the pins that remove rigid modes hold the same DOFs in both).
struct PreparedUcs {
  Model model;
  UcsTest ucs;
  DofMap dofs;
  double packing_seconds = 0, bonds_seconds = 0;
};

/// With `distribute` under mpirun the model comes as this rank's part, built by parts
/// (network_by_parts), with the walls and pins set on it collectively; bonds.floppy = "remove"
/// builds the whole model. A case of another test is refused (LoadingTest::refuse).
PreparedUcs prepare_ucs(const CaseConfig& c, GeometryCache* cache = nullptr,
                        bool distribute = false);

/// Summary fields every run reports: the model, the parameters and the UCS reading.
nlohmann::json describe_run(const CaseConfig& c, const PreparedUcs& prep, const UcsMeasures& m);
/// Its two halves: the specimen (from the whole model, before any cut) and the UCS reading.
nlohmann::json describe_specimen(const CaseConfig& c, const PreparedUcs& prep);
void add_measures(const UcsMeasures& u, nlohmann::json& j);

/// Solves the case; writes outputs into out_dir unless it is empty. Under mpirun with
/// `distribute`, the solve runs on each rank's part (cut_part) and the returned model is this
/// rank's part; the summary speaks for the whole. A caller that reads the whole model afterwards
/// passes distribute = false (every rank then keeps it).
StaticRun run_static_case(const CaseConfig& c, const std::string& out_dir,
                          StaticSession* session = nullptr, bool distribute = true);

} // namespace bdem
