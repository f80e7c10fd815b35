// test.type = "cutting": rock cutting (Sec. 3.4; drivers/CuttingTest), an explicit run until the
// cutter's tip has travelled test.cut_length (drivers/run_cutting).
#include "drivers/loading/LoadingTest.hpp"
#include "drivers/loading/report.hpp"
#include "drivers/run_cutting.hpp"

namespace bdem {
namespace {

class Cutting final : public LoadingTest {
public:
  std::string name() const override { return "cutting"; }
  std::string description() const override {
    return "a cutter driven through the top of a block held by three walls (Sec. 3.4)";
  }
  std::vector<Command> commands() const override { return {Command::explicit_run}; }
  std::string runs_where() const override {
    return "an explicit test (bonds breaking, walls that push only): run it with bdem explicit";
  }

  nlohmann::json run_explicit(const CaseConfig& c, const ExplicitRunOptions& o) const override {
    return run_cutting_case(c, o).summary;
  }

  std::string explicit_report(const CaseConfig& c, const nlohmann::json& j,
                              const std::string& resumed) const override {
    std::string t =
        printf_string("case %s (cutting)%s: %zu particles, %zu bonds (CN %.4f)\n", c.name.c_str(),
                      resumed.c_str(), j["particles"].get<std::size_t>(),
                      j["bonds"].get<std::size_t>(), j["CN"].get<double>());
    t += start_report(j);
    t +=
        printf_string("  %ld steps of dt %.4g s; cutter travelled %.4g m\n", j["steps"].get<long>(),
                      j["dt"].get<double>(), c.test.cutter_speed * j["time"].get<double>());
    t += printf_string("  cutting force x: peak %.6e N/m, mean %.6e N/m\n",
                       j["cutting"]["peak_force_x"].get<double>(),
                       j["cutting"]["mean_force_x"].get<double>());
    if (j.contains("fragments"))
      t += printf_string("  broken bonds %zu, fragments %zu, fracture length %.6g m\n",
                         j["broken_bonds"].get<std::size_t>(),
                         j["fragments"]["count"].get<std::size_t>(),
                         j["fracture_length"].get<double>());
    else
      t += "  bonds unbreakable (no bonds.tensile_strength or bonds.cohesion)\n";
    return t;
  }
};

} // namespace

const LoadingTest& cutting_loading_test() {
  static const Cutting test;
  return test;
}

} // namespace bdem
