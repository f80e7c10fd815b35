#include "app/commands.hpp"

#include <cstdio>
#include <exception>
#include <iostream>

#include "cases/run_case.hpp"

namespace bdem::app {

int run_static(const StaticArgs& a) {
  try {
    const CaseConfig c = load_case(a.case_file, a.overrides);
    const std::string out = a.out_dir.empty() ? "out/" + c.name : a.out_dir;
    const StaticRun run = run_static_case(c, out);
    const auto& j = run.summary;
    std::printf("case %s: %zu particles, %zu bonds (CN %.4f), %ld unknowns\n", c.name.c_str(),
                run.model.particles.size(), run.model.bonds.size(), j["CN"].get<double>(),
                run.result.unknowns);
    std::printf("  nu (Eq. 29)         %.6f\n", run.measures.nu);
    std::printf("  E (Eq. 30)          %.6e Pa\n", run.measures.E);
    std::printf("  E_internal (C-D)    %.6e Pa\n", run.measures.E_internal);
    std::printf("  plane strain nu'    %.6f   E' %.6e Pa (Eq. 31-32)\n",
                run.measures.nu_plane_strain, run.measures.E_plane_strain);
    std::printf("  top-wall force      %.6e N/m\n", run.measures.force);
    std::printf("  solver %s (%s), residual %.2e\n", j["solver"].get<std::string>().c_str(),
                j["ordering"].get<std::string>().c_str(), run.result.residual);
    const auto& s = j["seconds"];
    std::printf("  seconds: assemble %.3f, analyse %.3f, factor %.3f, solve %.3f, total %.3f\n",
                s["assemble"].get<double>(), s["analyse"].get<double>(), s["factor"].get<double>(),
                s["solve"].get<double>(), s["total"].get<double>());
    std::printf("  written: %s/summary.json, result.h5, result.xdmf\n", out.c_str());
    return 0;
  } catch (const CaseError& e) {
    std::cerr << "bdem: error in case: " << e.what() << "\n";
    return 2;
  } catch (const ModelError& e) {
    std::cerr << "bdem: cannot solve " << a.case_file << ": " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "bdem: " << e.what() << "\n";
    return 1;
  }
}

} // namespace bdem::app
