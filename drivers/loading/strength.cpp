// test.type = "ucs_failure" and "brazilian": the strength tests driven past the peak
// (drivers/StrengthTest, drivers/run_strength), explicit runs of one driver; `bdem strength`
// runs both on a case's material.
#include "drivers/loading/LoadingTest.hpp"
#include "drivers/loading/report.hpp"
#include "drivers/run_quasi_static.hpp"
#include "drivers/run_strength.hpp"

namespace bdem {
namespace {

class Strength final : public LoadingTest {
public:
  Strength(std::string name, std::string description)
      : name_(std::move(name)), description_(std::move(description)) {}
  std::string name() const override { return name_; }
  std::string description() const override { return description_; }
  std::vector<Command> commands() const override {
    return {Command::static_solve, Command::explicit_run};
  }
  std::string runs_where() const override {
    return "an explicit test (bonds breaking, walls that push only): run it with bdem explicit "
           "or bdem strength; with test.method = \"quasi_static\" (event by event on the "
           "implicit solver) with bdem static";
  }

  nlohmann::json solve_static(const CaseConfig& c, const std::string& out_dir,
                              StaticSession*) const override {
    if (c.test.method != "quasi_static")
      throw CaseError(c.file + ": test.type = \"" + name_ + "\" with test.method = \"" +
                      c.test.method +
                      "\" is an explicit run (bdem explicit or bdem strength); "
                      "bdem static runs it with test.method = \"quasi_static\", event by event");
    ExplicitRunOptions o;
    o.out_dir = out_dir;
    return run_quasi_static_case(c, o).summary;
  }
  std::string static_report(const CaseConfig&, const nlohmann::json& j) const override {
    return strength_report(j);
  }

  nlohmann::json run_explicit(const CaseConfig& c, const ExplicitRunOptions& o) const override {
    if (c.test.method == "quasi_static")
      throw CaseError(c.file + ": test.method = \"quasi_static\" breaks the bonds event by "
                               "event on the implicit solver: run it with bdem static (or bdem "
                               "strength)");
    return run_strength_case(c, o).summary;
  }

  std::string explicit_report(const CaseConfig& c, const nlohmann::json& j,
                              const std::string& resumed) const override {
    std::string t =
        resumed.empty() ? "" : printf_string("case %s%s\n", c.name.c_str(), resumed.c_str());
    return t + strength_report(j) + start_report(j);
  }

private:
  std::string name_, description_;
};

} // namespace

const LoadingTest& ucs_failure_loading_test() {
  static const Strength test("ucs_failure", "the UCS to failure between two platens that push "
                                            "only, to the peak strength and past it");
  return test;
}

const LoadingTest& brazilian_loading_test() {
  static const Strength test("brazilian", "diametral compression of a disk cut from the "
                                          "packing, to its tensile strength");
  return test;
}

} // namespace bdem
