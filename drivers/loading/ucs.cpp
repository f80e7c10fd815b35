// test.type = "ucs": the uniaxial compression test of Sec. 3.1.1 (drivers/UcsTest), statically
// (drivers/run_case), explicitly loaded to rest and cross-checked (drivers/run_explicit), swept
// and calibrated.
#include "drivers/build_model.hpp"
#include "drivers/loading/LoadingTest.hpp"
#include "drivers/loading/report.hpp"
#include "drivers/run_case.hpp"
#include "drivers/run_explicit.hpp"
#include "drivers/run_ucs3d.hpp"
#include "drivers/run_ucs3d_explicit.hpp"

namespace bdem {
namespace {

class Ucs final : public LoadingTest {
public:
  std::string name() const override { return "ucs"; }
  std::string description() const override {
    return "uniaxial compression between a fixed and a moving frictionless wall (Sec. 3.1.1): "
           "nu, E by Eq. 29-32";
  }
  std::vector<Command> commands() const override {
    return {Command::static_solve, Command::explicit_run, Command::crosscheck, Command::sweep,
            Command::calibrate};
  }
  std::string runs_where() const override {
    return "the UCS runs with bdem static, bdem explicit, bdem crosscheck, bdem sweep and bdem "
           "calibrate (bdem compare needs a boundary value problem: test.type = \"punch\")";
  }

  nlohmann::json solve_static(const CaseConfig& c, const std::string& out_dir,
                              StaticSession* session) const override {
    if (case_dimension(c) == 3) return run_ucs3d_static(c, out_dir);
    return run_static_case(c, out_dir, session).summary;
  }

  std::string static_report(const CaseConfig& c, const nlohmann::json& j) const override {
    if (j.value("dimension", 2) == 3) return ucs3d_report(c, j);
    std::string t =
        printf_string("case %s: %zu particles, %zu bonds (CN %.4f), %ld unknowns\n", c.name.c_str(),
                      j["particles"].get<std::size_t>(), j["bonds"].get<std::size_t>(),
                      j["CN"].get<double>(), j["dofs"].get<long>());
    t += readings(j);
    t += printf_string("  plane strain nu'    %.6f   E' %.6e Pa (Eq. 31-32)\n",
                       j["nu_plane_strain"].get<double>(), j["E_plane_strain"].get<double>());
    t += printf_string("  top-wall force      %.6e N/m\n", j["top_wall_force"].get<double>());
    if (c.loads.gravity > 0)
      t += printf_string("  (loads.gravity = %g m/s^2: these readings include the disks' weight; "
                         "Eq. 29-30 assume the wall's load alone)\n",
                         c.loads.gravity);
    t += printf_string("  solver %s (%s), residual %.2e\n", j["solver"].get<std::string>().c_str(),
                       j["ordering"].get<std::string>().c_str(), j["residual"].get<double>());
    if (j.contains("iterations"))
      t += printf_string("  iterations %d, KSP residual %.2e\n", j["iterations"].get<int>(),
                         j["ksp_residual"].get<double>());
    const auto& s = j["seconds"];
    t += printf_string(
        "  seconds: assemble %.3f, analyse %.3f, factor %.3f, solve %.3f, total %.3f\n",
        s["assemble"].get<double>(), s["analyse"].get<double>(), s["factor"].get<double>(),
        s["solve"].get<double>(), s["total"].get<double>());
    return t;
  }

  nlohmann::json run_explicit(const CaseConfig& c, const ExplicitRunOptions& o) const override {
    if (case_dimension(c) == 3) return run_ucs3d_explicit(c, o).summary;
    return run_explicit_case(c, o).summary;
  }

  std::string explicit_report(const CaseConfig& c, const nlohmann::json& j,
                              const std::string& resumed) const override {
    if (j.value("dimension", 2) == 3) return ucs3d_explicit_report(c, j, resumed);
    std::string t = printf_string("case %s%s: %zu particles, %zu bonds (CN %.4f)\n", c.name.c_str(),
                                  resumed.c_str(), j["particles"].get<std::size_t>(),
                                  j["bonds"].get<std::size_t>(), j["CN"].get<double>());
    t += printf_string(
        "  explicit: %ld steps of dt %.4g s (stability limit %.4g s), %s\n", j["steps"].get<long>(),
        j["dt"].get<double>(), j["critical_dt"].get<double>(),
        j["converged"].get<bool>() ? "static tolerance reached"
                                   : "STOPPED BY explicit.max_steps before reaching the tolerance");
    t += readings(j);
    t += printf_string("  seconds %.3f\n", j["seconds"]["total"].get<double>());
    return t;
  }

private:
  // Eq. 29-30 and the central strain fit, as both solvers report them.
  static std::string readings(const nlohmann::json& j) {
    std::string t = printf_string("  nu (Eq. 29)         %.6f\n", j["nu"].get<double>());
    t += printf_string("  E (Eq. 30)          %.6e Pa\n", j["E"].get<double>());
    t += printf_string("  E_internal (C-D)    %.6e Pa\n", j["E_internal"].get<double>());
    t += printf_string("  nu_fit, E_fit       %.6f   %.6e Pa (strain fit, %d central disks)\n",
                       j["nu_fit"].get<double>(), j["E_fit"].get<double>(),
                       j["fit_particles"].get<int>());
    return t;
  }
};

} // namespace

const LoadingTest& ucs_loading_test() {
  static const Ucs test;
  return test;
}

} // namespace bdem
