// test.type = "punch": the elastic boundary value problem of Sec. 3.1.2 (drivers/PunchTest),
// solved statically (drivers/run_punch) and compared with continuum elasticity
// (drivers/run_compare).
#include "drivers/loading/LoadingTest.hpp"
#include "drivers/loading/report.hpp"
#include "drivers/run_punch.hpp"

namespace bdem {
namespace {

class Punch final : public LoadingTest {
public:
  std::string name() const override { return "punch"; }
  std::string description() const override {
    return "a rigid frictionless punch pressed into the specimen's top, held by frictionless "
           "walls (Sec. 3.1.2)";
  }
  std::vector<Command> commands() const override {
    return {Command::static_solve, Command::compare};
  }
  std::string runs_where() const override {
    return "the punch test runs with bdem static and bdem compare";
  }

  nlohmann::json solve_static(const CaseConfig& c, const std::string& out_dir,
                              StaticSession* session) const override {
    return run_punch_case(c, out_dir, session).summary;
  }

  std::string static_report(const CaseConfig& c, const nlohmann::json& j) const override {
    std::string t =
        printf_string("case %s: punch test, %zu particles, %zu bonds (CN %.4f), %ld unknowns\n",
                      c.name.c_str(), j["particles"].get<std::size_t>(),
                      j["bonds"].get<std::size_t>(), j["CN"].get<double>(), j["dofs"].get<long>());
    const bool three_d = j.value("dimension", 2) == 3;
    if (three_d)
      t += printf_string("  3D, plane strain (uz = 0 on every particle), depth %.4g m\n",
                         j["depth"].get<double>());
    t += printf_string("  punch x in [%.4g, %.4g] m on %d %s, pressed %.4g m; supports:",
                       j["punch"]["xa"].get<double>(), j["punch"]["xb"].get<double>(),
                       j["punch_contacts"].get<int>(), three_d ? "spheres" : "disks",
                       c.test.displacement);
    for (const auto& w : c.test.supports)
      t += " " + w;
    if (three_d)
      t += printf_string("\n  punch force         %.6e N (%.6e N/m of depth)\n",
                         j["punch_force"].get<double>(), j["punch_force_per_depth"].get<double>());
    else
      t += printf_string("\n  punch force         %.6e N/m\n", j["punch_force"].get<double>());
    t += printf_string("  mean settlement     %.6e m under the punch\n",
                       j["punch_mean_settlement"].get<double>());
    t += printf_string("  solver %s (%s), residual %.2e, total %.3f s\n",
                       j["solver"].get<std::string>().c_str(),
                       j["ordering"].get<std::string>().c_str(), j["residual"].get<double>(),
                       j["seconds"]["total"].get<double>());
    return t;
  }
};

} // namespace

const LoadingTest& punch_loading_test() {
  static const Punch test;
  return test;
}

} // namespace bdem
