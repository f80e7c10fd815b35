#include "drivers/loading/LoadingTest.hpp"

#include <algorithm>

#include "drivers/build_model.hpp"

namespace bdem {

const std::vector<Command>& test_commands() {
  static const std::vector<Command> all = {Command::static_solve, Command::explicit_run,
                                           Command::crosscheck,   Command::sweep,
                                           Command::calibrate,    Command::compare};
  return all;
}

std::string command_name(Command c) {
  switch (c) {
  case Command::static_solve:
    return "static";
  case Command::explicit_run:
    return "explicit";
  case Command::crosscheck:
    return "crosscheck";
  case Command::sweep:
    return "sweep";
  case Command::calibrate:
    return "calibrate";
  case Command::compare:
    return "compare";
  }
  return "?";
}

bool LoadingTest::runs(Command c) const {
  const std::vector<Command> mine = commands();
  return std::find(mine.begin(), mine.end(), c) != mine.end();
}

void LoadingTest::refuse(const CaseConfig& c) const {
  throw CaseError(c.file + ": test.type = \"" + name() + "\": " + runs_where());
}

nlohmann::json LoadingTest::solve_static(const CaseConfig& c, const std::string&,
                                         StaticSession*) const {
  refuse(c);
}

std::string LoadingTest::static_report(const CaseConfig& c, const nlohmann::json&) const {
  refuse(c);
}

nlohmann::json LoadingTest::run_explicit(const CaseConfig& c, const ExplicitRunOptions&) const {
  refuse(c);
}

std::string LoadingTest::explicit_report(const CaseConfig& c, const nlohmann::json&,
                                         const std::string&) const {
  refuse(c);
}

const LoadingTest& find_loading_test(const std::string& name) {
  std::string names;
  for (const LoadingTest* t : loading_tests()) {
    if (t->name() == name) return *t;
    names += (names.empty() ? "" : ", ") + t->name();
  }
  throw CaseError("test.type: '" + name + "' is not one of: " + names);
}

const LoadingTest& test_for(const CaseConfig& c, Command command) {
  const LoadingTest& t = find_loading_test(c.test.type);
  // In 3D: the UCS's static solve, explicit run, cross-check and calibration (drivers/run_ucs3d,
  // run_ucs3d_explicit, calibrate_dlsm); the punch's static solve and comparison (run_punch,
  // run_compare).
  if (command != Command::static_solve && command != Command::explicit_run &&
      command != Command::crosscheck && command != Command::calibrate &&
      command != Command::compare)
    refuse_3d(c, "bdem " + command_name(command));
  if (t.name() != "ucs" && t.name() != "punch") refuse_3d(c, "test.type = \"" + t.name() + "\"");
  if (t.name() == "punch" && (command == Command::explicit_run || command == Command::crosscheck))
    refuse_3d(c, "bdem " + command_name(command) + " with test.type = \"punch\"");
  if (!t.runs(command)) t.refuse(c);
  return t;
}

} // namespace bdem
