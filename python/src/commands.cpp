#include "commands.hpp"

#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <limits>
#include <sstream>

#include "case.hpp"
#include "drivers/build_model.hpp"
#include "drivers/calibrate.hpp"
#include "drivers/loading/LoadingTest.hpp"
#include "drivers/run_analyze.hpp"
#include "drivers/run_compare.hpp"
#include "drivers/run_explicit.hpp"
#include "drivers/run_strength.hpp"
#include "drivers/run_sweep.hpp"
#include "drivers/run_ucs3d_explicit.hpp"
#include "errors.hpp"
#include "io/Checkpoint.hpp"
#include "parallel/petsc_runtime.hpp"

namespace py = pybind11;

namespace bdem::python {
namespace {

// JSON to Python through Python's own parser: nlohmann writes doubles to round trip, so the dict
// holds the very numbers of summary.json.
py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// The drivers' progress hook: with the GIL taken back, Ctrl-C (PyErr_CheckSignals) and the
// user's callback. A Python exception from either unwinds the run as any error does: its outputs
// are not committed, and the last checkpoint.h5 (checkpoint_every) stays for bdem.resume. The
// callback is a borrowed handle: the caller's reference keeps it alive during the run, and a
// handle can be copied without the GIL.
std::function<void(const ExplicitProgress&)> explicit_hook(py::handle callback) {
  return [callback](const ExplicitProgress& p) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!callback.is_none()) callback(p);
  };
}

struct ExplicitControls {
  long every = 0, history_every = 10, checkpoint_every = 0;
  std::vector<double> frame_times;
};

// The CLI's controls (ExplicitRunOptions::controls) with the Python progress hook.
ExplicitRunOptions explicit_options(const ExplicitControls& a, const std::string& out,
                                    py::handle progress) {
  ExplicitRunOptions o = ExplicitRunOptions::controls(out, a.every, a.history_every,
                                                      a.checkpoint_every, a.frame_times);
  o.progress = explicit_hook(progress);
  return o;
}

// The CLI's --petsc options live as long as its process, one run; here they are for one call,
// taken out of PETSc's global database again however the call ends.
class PetscOptionsForOneCall {
public:
  explicit PetscOptionsForOneCall(const std::string& options) {
    if (options.empty()) return;
    std::istringstream words(options);
    for (std::string w; words >> w;)
      if (w.size() > 1 && w[0] == '-' && std::isalpha(static_cast<unsigned char>(w[1])))
        names_.push_back(w);
    petsc_insert_options(options);
  }
  ~PetscOptionsForOneCall() {
    for (const auto& n : names_)
      try {
        petsc_clear_option(n);
      } catch (const std::exception&) {
        // Nothing to undo if PETSc refuses: the next call's check names what is left.
      }
  }
  PetscOptionsForOneCall(const PetscOptionsForOneCall&) = delete;
  PetscOptionsForOneCall& operator=(const PetscOptionsForOneCall&) = delete;

private:
  std::vector<std::string> names_;
};

py::object static_solve(const CaseConfig& given, const std::string& out, const std::string& petsc) {
  // PETSc options ask for PETSc where the case leaves the choice open (as `bdem static --petsc`).
  CaseConfig c = given;
  if (!petsc.empty() && c.solver.type == "auto") c.solver.type = "petsc";
  const nlohmann::json j = released(c.file, [&] {
    if (!petsc.empty() && c.solver.type != "petsc")
      throw CaseError("--petsc is for solver.type = \"petsc\", and " + c.file +
                      " solves with solver.type = \"" + c.solver.type +
                      "\" (add --set solver.type=petsc)");
    const PetscOptionsForOneCall options(petsc);
    return test_for(c, Command::static_solve).solve_static(c, out, nullptr);
  });
  return to_python(j);
}

py::object explicit_run(const CaseConfig& c, const std::string& out, const ExplicitControls& a,
                        const py::object& progress) {
  const ExplicitRunOptions o = explicit_options(a, out, progress);
  return to_python(
      released(c.file, [&] { return test_for(c, Command::explicit_run).run_explicit(c, o); }));
}

// As app's run_resume: the case and the frame, history and checkpoint intervals from
// DIR/checkpoint.h5 (a control < 0: as the interrupted run had it).
py::object resume(const std::string& dir, const ExplicitControls& given,
                  const py::object& progress) {
  const std::string where = (std::filesystem::path(dir) / "checkpoint.h5").string();
  return to_python(released(where, [&] {
    const Checkpoint cp = read_checkpoint(where);
    CaseConfig c = parse_case(cp.case_toml, where);
    if (!cp.case_name.empty()) c.name = cp.case_name;
    if (!cp.case_file.empty()) c.file = cp.case_file;
    const auto as_run = [&](long value, const std::string& key, long least) {
      return value >= 0 ? value
                        : static_cast<long>(
                              cp.state.count_in(key, least, std::numeric_limits<long>::max()));
    };
    ExplicitControls a = given;
    a.every = as_run(given.every, "driver/every", 0);
    a.history_every = as_run(given.history_every, "driver/history_every", 1);
    a.checkpoint_every = as_run(given.checkpoint_every, "driver/checkpoint_every", 1);
    ExplicitRunOptions o = explicit_options(a, dir, progress);
    o.resume = &cp;
    return test_for(c, Command::explicit_run).run_explicit(c, o);
  }));
}

py::tuple crosscheck(const CaseConfig& c, const std::string& out, const py::object& progress) {
  const ExplicitRunOptions o = explicit_options({}, out, progress);
  bool agrees = false;
  const nlohmann::json j = released(c.file, [&] {
    if (case_dimension(c) == 3) {
      test_for(c, Command::crosscheck);
      const Crosscheck3d x = run_ucs3d_crosscheck(c, o);
      agrees = x.agrees;
      return x.summary;
    }
    const Crosscheck x = run_crosscheck(c, o);
    agrees = x.agrees;
    return x.summary;
  });
  return py::make_tuple(to_python(j), agrees);
}

py::object analyze(const CaseConfig& c, const std::string& out) {
  return to_python(released(c.file, [&] { return run_analyze_case(c, out); }));
}

py::object sweep(const std::string& case_file, const std::vector<std::string>& overrides,
                 const std::vector<std::string>& vary, const std::string& out,
                 const py::object& progress) {
  SweepOptions o;
  o.case_file = case_file;
  o.overrides = overrides;
  o.out_dir = out;
  const py::handle callback = progress;
  o.progress = [callback](std::size_t done, std::size_t total, const std::string& label) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!callback.is_none()) callback(done, total, label);
  };
  const SweepResult r = released(case_file, [&] {
    for (const auto& v : vary)
      o.axes.push_back(parse_vary(v));
    return run_sweep(o);
  });
  const nlohmann::json j = {{"points", r.points},
                            {"failed", r.failed},
                            {"analyses", r.analyses},
                            {"packings_built", r.packings_built},
                            {"networks_formed", r.networks_formed},
                            {"seconds", r.seconds}};
  return to_python(j);
}

// The driver's search; what `bdem calibrate` writes (the calibrated case file, calibration.json)
// is the caller's: the result holds the calibrated case.
py::tuple calibrate_case(const CaseConfig& c, const CalibrationTarget& t) {
  const CalibrationResult r = released(c.file, [&] { return bdem::calibrate(c, t); });
  nlohmann::json j = {{"case", c.name},
                      {"target", {{"E", t.E}, {"nu", t.nu}, {"plane_strain", t.plane_strain}}},
                      {"reading", {{"modulus", t.modulus}, {"poisson", t.poisson}}},
                      {"reached", r.reached},
                      {"message", r.message},
                      {"closed_form", r.closed_form},
                      {"nu", r.nu},
                      {"E", r.E},
                      {"ks_ratio", r.calibrated.bonds.ks_ratio},
                      {"kn", r.calibrated.bonds.kn},
                      {"affine_ks_ratio", r.affine_ks_ratio},
                      {"affine_kn", r.affine_kn},
                      {"solves", r.solves},
                      {"seconds", r.seconds},
                      {"geometry_seconds", r.geometry_seconds},
                      {"log", r.log}};
  if (r.closed_form) j["check"] = r.check, j["alpha"] = r.alpha;
  if (r.calibrated.bonds.target_cn) j["target_cn"] = *r.calibrated.bonds.target_cn;
  return py::make_tuple(to_python(j), r.calibrated);
}

py::object compare(const CaseConfig& c, const std::string& out) {
  return to_python(released(c.file, [&] { return run_compare(c, out).summary; }));
}

py::object strength(const CaseConfig& c, const std::string& out, const ExplicitControls& a,
                    const py::object& progress) {
  const ExplicitRunOptions o = explicit_options(a, out, progress);
  return to_python(released(c.file, [&] { return run_strength_pair(c, o); }));
}

ExplicitControls controls(long every, long history_every, long checkpoint_every,
                          const std::vector<double>& frame_times) {
  return {every, history_every, checkpoint_every, frame_times};
}

} // namespace

void register_commands(py::module_& m) {
  py::class_<ExplicitProgress>(m, "ExplicitProgress",
                               "What an explicit run's progress callback is given, now and then.")
      .def_readonly("step", &ExplicitProgress::step)
      .def_readonly("max_steps", &ExplicitProgress::max_steps)
      .def_readonly("time", &ExplicitProgress::time)
      .def_readonly("wall_displacement", &ExplicitProgress::wall_displacement)
      .def_readonly("unbalanced_ratio", &ExplicitProgress::unbalanced_ratio)
      .def_readonly("kinetic_energy", &ExplicitProgress::kinetic_energy)
      .def_readonly("loading", &ExplicitProgress::loading)
      .def_readonly("target_displacement", &ExplicitProgress::target_displacement)
      .def_readonly("tolerance", &ExplicitProgress::tolerance)
      .def("__repr__", [](const ExplicitProgress& p) {
        return "<bdem.ExplicitProgress step " + std::to_string(p.step) + " of at most " +
               std::to_string(p.max_steps) + ">";
      });

  using namespace py::literals;
  m.def("_static", &static_solve, "case"_a, "out"_a, "petsc"_a);
  m.def(
      "_explicit",
      [](const CaseConfig& c, const std::string& out, long every, long history_every,
         long checkpoint_every, const std::vector<double>& frame_times, const py::object& cb) {
        return explicit_run(c, out, controls(every, history_every, checkpoint_every, frame_times),
                            cb);
      },
      "case"_a, "out"_a, "every"_a, "history_every"_a, "checkpoint_every"_a, "frame_times"_a,
      "progress"_a);
  m.def(
      "_resume",
      [](const std::string& dir, long every, long history_every, long checkpoint_every,
         const py::object& cb) {
        return resume(dir, controls(every, history_every, checkpoint_every, {}), cb);
      },
      "dir"_a, "every"_a, "history_every"_a, "checkpoint_every"_a, "progress"_a);
  m.def("_crosscheck", &crosscheck, "case"_a, "out"_a, "progress"_a);
  m.def("_analyze", &analyze, "case"_a, "out"_a);
  m.def("_sweep", &sweep, "case_file"_a, "overrides"_a, "vary"_a, "out"_a, "progress"_a);
  m.def(
      "_calibrate",
      [](const CaseConfig& c, double E, double nu, bool plane_strain, const std::string& modulus,
         const std::string& poisson) {
        CalibrationTarget t;
        t.E = E;
        t.nu = nu;
        t.plane_strain = plane_strain;
        t.modulus = modulus;
        t.poisson = poisson;
        return calibrate_case(c, t);
      },
      "case"_a, "E"_a, "nu"_a, "plane_strain"_a, "modulus"_a, "poisson"_a);
  m.def("_compare", &compare, "case"_a, "out"_a);
  m.def(
      "_strength",
      [](const CaseConfig& c, const std::string& out, long every, long history_every,
         const py::object& cb) {
        return strength(c, out, controls(every, history_every, 0, {}), cb);
      },
      "case"_a, "out"_a, "every"_a, "history_every"_a, "progress"_a);
  m.def("_toml_value", [](const py::object& v) { return toml_value(v); });
}

} // namespace bdem::python
