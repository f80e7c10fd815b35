#pragma once
// Loading tests registered by name (test.type picks one), as LAMMPS registers its styles: each
// test is a class in its own file under drivers/loading/ and one line of drivers/registry.cpp.
// A test says which commands run it and where it runs for one that does not; the commands look
// it up and ask it to run and to report, instead of comparing names. Its walls, pins and
// measures are its own classes (UcsTest, PunchTest, CuttingTest, StrengthTest), its runs its
// drivers (run_case, run_punch, run_cutting, run_strength).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/CaseFile.hpp"

namespace bdem {

struct ExplicitRunOptions;
struct StaticSession;

/// The commands that run a case's test (`bdem resume` goes with explicit). `bdem analyze` and
/// `bdem strength` take the packing and bonds of a case of any test: they are no test's.
enum class Command { static_solve, explicit_run, crosscheck, sweep, calibrate, compare };
/// Every Command, in the order --help lists them.
const std::vector<Command>& test_commands();
/// As the command line spells it: "static", "explicit", ...
std::string command_name(Command c);

class LoadingTest {
public:
  virtual ~LoadingTest() = default;
  /// Its test.type.
  virtual std::string name() const = 0;
  /// What it is, in one line (for --help).
  virtual std::string description() const = 0;
  /// The commands that run it.
  virtual std::vector<Command> commands() const = 0;
  bool runs(Command c) const;
  /// For a command that does not run it: where it runs (after `FILE: test.type = "NAME": `).
  virtual std::string runs_where() const = 0;

  /// `bdem static`, and a point of `bdem sweep` where the test runs there: the static solve of
  /// the case with the test's walls, pins and measures, through the session when given (under
  /// mpirun distributed over the ranks); writes its outputs into out_dir unless it is empty.
  /// Returns summary.json. Not declared: refuses, as refuse() does.
  virtual nlohmann::json solve_static(const CaseConfig& c, const std::string& out_dir,
                                      StaticSession* session) const;
  /// What `bdem static` prints of that summary, before the line saying where it went.
  virtual std::string static_report(const CaseConfig& c, const nlohmann::json& summary) const;
  /// `bdem explicit` and `bdem resume`: the explicit run (o.resume: from a checkpoint). Returns
  /// summary.json (`stopped_by` "max_steps" when explicit.max_steps came first).
  virtual nlohmann::json run_explicit(const CaseConfig& c, const ExplicitRunOptions& o) const;
  /// What `bdem explicit` prints of that summary, before the lines saying where it went;
  /// `resumed` (" resumed at step N", or empty) follows the case's name.
  virtual std::string explicit_report(const CaseConfig& c, const nlohmann::json& summary,
                                      const std::string& resumed) const;

  /// CaseError `FILE: test.type = "NAME": <runs_where()>`.
  [[noreturn]] void refuse(const CaseConfig& c) const;
};

/// Every registered test, in registration order (drivers/registry.cpp).
const std::vector<const LoadingTest*>& loading_tests();
/// The test named `name`; a CaseError listing the registered names when there is none.
const LoadingTest& find_loading_test(const std::string& name);
/// The case's test when `command` runs it; else its refusal (LoadingTest::refuse).
const LoadingTest& test_for(const CaseConfig& c, Command command);

} // namespace bdem
