#pragma once
// Runs a case end to end: model from its parts, the test's walls and pins, the static solve, the
// test's measurements; and writes DIR/result.h5, DIR/result.xdmf and DIR/summary.json.
#include <nlohmann/json.hpp>
#include <string>

#include "cases/UcsTest.hpp"
#include "io/CaseFile.hpp"
#include "model/Model.hpp"
#include "solvers/StaticSolve.hpp"

namespace bdem {

struct StaticRun {
  Model model;
  StaticResult result;
  UcsPoints points{};
  UcsMeasures measures;
  nlohmann::json summary;
};

/// Solves the case; writes outputs into out_dir unless it is empty.
StaticRun run_static_case(const CaseConfig& c, const std::string& out_dir);

} // namespace bdem
