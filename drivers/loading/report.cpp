#include "drivers/loading/report.hpp"

#include <cstdarg>
#include <cstdio>
#include <vector>

namespace bdem {

std::string printf_string(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::vector<char> text(static_cast<std::size_t>(n > 0 ? n : 0) + 1);
  std::vsnprintf(text.data(), text.size(), format, again);
  va_end(again);
  return std::string(text.data(), text.size() - 1);
}

std::string start_report(const nlohmann::json& j) {
  if (!j.contains("start") || j["start"]["from"] != "static" || j["start"].contains("resumed"))
    return "";
  const auto& s = j["start"];
  std::string text =
      printf_string("  started from the static equilibrium: %zu disks pressing the walls, %d "
                    "solves\n",
                    s["wall_contacts"].get<std::size_t>(), s["solves"].get<int>());
  if (s["overstressed_bonds"].get<std::size_t>() > 0)
    text += printf_string("  WARNING: %zu bonds are loaded past their strength in that "
                          "equilibrium and break at the first step\n",
                          s["overstressed_bonds"].get<std::size_t>());
  return text;
}

std::string strength_report(const nlohmann::json& j) {
  const auto& st = j["strength"];
  const bool brazilian = j["test"] == "brazilian";
  std::string t = printf_string(
      "case %s (%s): %zu particles, %zu bonds (CN %.4f)\n", j["case"].get<std::string>().c_str(),
      j["test"].get<std::string>().c_str(), j["particles"].get<std::size_t>(),
      j["bonds"].get<std::size_t>(), j["CN"].get<double>());
  if (j.value("method", "") == "quasi_static") {
    const auto& e = j["events"];
    t += printf_string("  quasi-static: %zu events (%ld factor updates, %ld factorisations), "
                       "stopped by %s%s%s\n",
                       e["count"].get<std::size_t>(), e["updates"].get<long>(),
                       e["refactors"].get<long>(), j["stopped_by"].get<std::string>().c_str(),
                       j.contains("stop_reason") ? ": " : "",
                       j.value("stop_reason", std::string()).c_str());
  } else {
    t += printf_string("  %ld steps of dt %.4g s, stopped by %s at strain %.4g\n",
                       j["steps"].get<long>(), j["dt"].get<double>(),
                       j["stopped_by"].get<std::string>().c_str(),
                       st["velocity"].get<double>() * j["time"].get<double>() /
                           (brazilian ? st["diameter"] : st["height"]).get<double>());
  }
  t += printf_string("  %s %.6e Pa (%s) at strain %.4g\n",
                     brazilian ? "tensile strength" : "peak strength (UCS)",
                     st["peak_stress"].get<double>(), st["formula"].get<std::string>().c_str(),
                     st["strain_at_peak"].get<double>());
  if (!brazilian) t += printf_string("  E50 %.6e Pa\n", st["E50"].get<double>());
  t +=
      printf_string("  broken bonds %zu (%zu at the peak; tension %zu, shear %zu), fragments %zu\n",
                    j["broken_bonds"].get<std::size_t>(), st["broken_at_peak"].get<std::size_t>(),
                    st["broken_tension"].get<std::size_t>(), st["broken_shear"].get<std::size_t>(),
                    j["fragments"]["count"].get<std::size_t>());
  return t;
}

} // namespace bdem
