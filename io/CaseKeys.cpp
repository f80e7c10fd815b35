#include "io/CaseKeys.hpp"

#include <algorithm>
#include <limits>
#include <set>
#include <stdexcept>

#include "interactions/law_registry.hpp"

namespace bdem {
namespace {

// bonds.law's help: the registered laws with their descriptions (interactions/law_registry).
std::string law_help() {
  std::string h = "the force law of the bonds; registered laws:";
  for (const std::string& name : bond_law_names()) {
    h += name == bond_law_names().front() ? " " : ", ";
    h += name;
    h += " (";
    h += bond_law_style(name).description;
    h += ")";
  }
  return h;
}

// Scales. Lengths from a micrometre to a thousand kilometres, stiffnesses from 1e-6 to 1e24 N/m,
// densities from 1e-3 to 1e6 kg/m^3, accelerations up to 1e6 m/s^2: the largest products the
// solvers form (a bond force kn * u <= 1e30 N, a rotational stiffness kn * d^2 <= 1e36 N m, a
// disk's weight rho * d^2 * g <= 1e24 N) stay below 1e40 even summed over 1e10 disks, so their
// squares in the residual norms (1e80) are far from double's 1e308, and the smallest (1e-18 N)
// far from its 1e-308.
constexpr double kLengthMin = 1e-6, kLengthMax = 1e6;
constexpr double kStiffMin = 1e-6, kStiffMax = 1e24;
constexpr double kStrengthMax = 1e13; ///< Pa: above any rock's or metal's (diamond ~1e11)
constexpr double kRatioMax = 1e3;     ///< ks/kn: nu approaches -1 from ks/kn ~ 1e2 on
constexpr double kFrictionMax = 1e3;  ///< a Coulomb coefficient beyond which nothing slips
constexpr double kSpeedMax = 1e4;     ///< m/s: above rock's P-wave speeds

// Disk sizes and boxes from a micrometre; the lengths set against them (a skin, a jaw, a depth of
// cut) from a nanometre.
constexpr NumberRange kDiskLength{kLengthMin, kLengthMax};
constexpr NumberRange kLength{1e-3 * kLengthMin, kLengthMax};
constexpr NumberRange kStiffness{kStiffMin, kStiffMax};
constexpr NumberRange kStrength{0, kStrengthMax, true};
constexpr NumberRange kStiffnessRatio{0, kRatioMax};
// The DLSM takes ks < 0 (the paper's Fig. 14) down to its infinite lattice's stability bound,
// ks/kn = -2/3, where the affine shear modulus (kn + 1.5 ks) / d vanishes (docs/dlsm.md); the 2D
// laws refuse any negative value (drivers/build_model).
constexpr NumberRange kBondStiffnessRatio{-2.0 / 3.0, kRatioMax, true};
constexpr NumberRange kFriction{0, kFrictionMax};

// The seed goes to std::mt19937_64 as a uint64, which distinguishes every value; TOML integers
// are int64, so the non-negative ones are the seeds a case can name, all distinct.
constexpr std::int64_t kSeedMax = std::numeric_limits<std::int64_t>::max();
// Triangle packings: rows x N disks; the memory check (drivers/build_model) refuses what does not
// fit long before these, which keep N * rows and the row arithmetic inside int.
constexpr std::int64_t kRowsMax = 100000;

// A key under construction: the kind's builder below, then what differs from the usual.
struct Entry : CaseKey {
  Entry&& by_default(std::string text) && {
    default_text = std::move(text);
    return std::move(*this);
  }
  Entry&& written_when(bool (*when)(const CaseConfig&)) && {
    written_if = when;
    return std::move(*this);
  }
  Entry&& accepted_when(bool (*when)(const CaseConfig&), std::string where) && {
    accepted_if = when;
    accepted_text = std::move(where);
    return std::move(*this);
  }
};

Entry make(std::string path, AnyCaseField field, std::string help) {
  Entry e;
  e.path = std::move(path);
  e.field = field;
  e.help = std::move(help);
  return e;
}

Entry number(std::string path, AnyCaseField field, NumberRange range, std::string help) {
  Entry e = make(std::move(path), field, std::move(help));
  if (!e.is_number()) throw std::logic_error(e.path + ": a number key needs a double field");
  e.range = range;
  return e;
}

Entry integer(std::string path, AnyCaseField field, std::int64_t lo, std::int64_t hi,
              std::string help) {
  Entry e = make(std::move(path), field, std::move(help));
  // The reader stores the checked int64 in the field: its range must fit the field's type.
  const bool fits = std::visit(
      [&](const auto& f) {
        using T = std::remove_cvref_t<decltype(f.of(std::declval<CaseConfig&>()))>;
        if constexpr (std::is_integral_v<T>)
          return lo >= std::numeric_limits<T>::min() && hi <= std::numeric_limits<T>::max();
        return false;
      },
      e.field);
  if (!fits) throw std::logic_error(e.path + ": its range does not fit its integer field");
  e.irange = IntegerRange{lo, hi};
  return e;
}

Entry text(std::string path, AnyCaseField field, std::vector<std::string> choices,
           std::string help) {
  Entry e = make(std::move(path), field, std::move(help));
  if (!e.is_string()) throw std::logic_error(e.path + ": a string key needs a string field");
  e.choices = std::move(choices);
  return e;
}

Entry list(std::string path, AnyCaseField field, std::vector<std::string> choices,
           std::string help) {
  Entry e = make(std::move(path), field, std::move(help));
  if (!e.is_list()) throw std::logic_error(e.path + ": an array key needs a vector field");
  e.choices = std::move(choices);
  return e;
}

// The packing's own keys are written for its type only.
bool triangle_packing(const CaseConfig& c) {
  return c.packing.type == "triangle";
}
bool random_packing(const CaseConfig& c) {
  return c.packing.type == "random";
}
bool file_packing(const CaseConfig& c) {
  return c.packing.type == "file";
}
bool given_pairs(const CaseConfig& c) {
  return !c.bonds.pairs.empty();
}
bool cubic_packing(const CaseConfig& c) {
  return c.packing.type == "cubic";
}
// The keys of the 2D packings and of Eq. 12's bonds mean nothing to the cubic lattice, whose
// bonds are its face and edge neighbours: a case giving them with it is refused.
bool not_cubic_packing(const CaseConfig& c) {
  return !cubic_packing(c);
}
bool diameter_packing(const CaseConfig& c) {
  return triangle_packing(c) || cubic_packing(c);
}
// test.plane is written where it means something (3D) or was changed.
bool plane_written(const CaseConfig& c) {
  return cubic_packing(c) || c.test.plane != "stress";
}
constexpr const char* kNotCubic = "packing.type other than \"cubic\"";
// The cubic lattice's counts: two layers at least (a one-layer block's particles have no
// neighbours out of its plane, and the DLSM's local strain needs them).
constexpr std::int64_t kCubicMax = 10000;
// No lines means the default lines, which an empty array would not say.
bool has_lines(const CaseConfig& c) {
  return !c.compare.lines.empty();
}

std::vector<CaseKey> build_table() {
  using C = CaseConfig;
  using P = PackingConfig;
  using B = BondsConfig;
  using K = ContactsConfig;
  using T = TestConfig;
  using X = ExplicitConfig;
  const std::vector<Entry> entries = {
      text("packing.type", case_field<&C::packing, &P::type>(),
           {"triangle", "random", "file", "cubic"}, "particle arrangement"),
      integer("packing.N", case_field<&C::packing, &P::N>(), 2, kRowsMax,
              "triangle: disks in the bottom row")
          .written_when(triangle_packing)
          .accepted_when(not_cubic_packing, kNotCubic),
      integer("packing.rows", case_field<&C::packing, &P::rows>(), 2, kRowsMax,
              "triangle: number of rows")
          .by_default("N")
          .written_when(triangle_packing)
          .accepted_when(not_cubic_packing, kNotCubic),
      number("packing.diameter", case_field<&C::packing, &P::diameter>(), kDiskLength,
             "triangle: disk diameter d (m); cubic: sphere diameter and lattice spacing d (m)")
          .written_when(diameter_packing),
      integer("packing.nx", case_field<&C::packing, &P::nx>(), 2, kCubicMax,
              "cubic: spheres along x")
          .written_when(cubic_packing)
          .accepted_when(cubic_packing, "packing.type = \"cubic\""),
      integer("packing.ny", case_field<&C::packing, &P::ny>(), 2, kCubicMax,
              "cubic: spheres along y (the UCS loads along y)")
          .written_when(cubic_packing)
          .accepted_when(cubic_packing, "packing.type = \"cubic\""),
      integer("packing.nz", case_field<&C::packing, &P::nz>(), 2, kCubicMax,
              "cubic: spheres along z")
          .written_when(cubic_packing)
          .accepted_when(cubic_packing, "packing.type = \"cubic\""),
      number("packing.width", case_field<&C::packing, &P::width>(), kDiskLength,
             "random: box width (m)")
          .written_when(random_packing)
          .accepted_when(not_cubic_packing, kNotCubic),
      number("packing.height", case_field<&C::packing, &P::height>(), kDiskLength,
             "random: box height (m)")
          .written_when(random_packing)
          .accepted_when(not_cubic_packing, kNotCubic),
      number("packing.rmin", case_field<&C::packing, &P::rmin>(), kDiskLength,
             "random: smallest radius (m)")
          .written_when(random_packing)
          .accepted_when(not_cubic_packing, kNotCubic),
      number("packing.rmax", case_field<&C::packing, &P::rmax>(), kDiskLength,
             "random: largest radius (m)")
          .written_when(random_packing)
          .accepted_when(not_cubic_packing, kNotCubic),
      integer("packing.seed", case_field<&C::packing, &P::seed>(), 0, kSeedMax,
              "random: seed of std::mt19937_64 (same seed, same packing)")
          .written_when(random_packing)
          .accepted_when(not_cubic_packing, kNotCubic),
      number("packing.fraction", case_field<&C::packing, &P::fraction>(), {0, 0.86, true},
             "random: solid fraction")
          .written_when(random_packing)
          .accepted_when(not_cubic_packing, kNotCubic),
      text("packing.file", case_field<&C::packing, &P::file>(), {},
           "file: CSV (x, y, r per line; x, y, z, r for a 3D model) or a result.h5, relative "
           "to the case file")
          .by_default("none")
          .written_when(file_packing)
          .accepted_when(not_cubic_packing, kNotCubic),
      number("packing.density", case_field<&C::packing, &P::density>(), {1e-3, 1e6},
             "density (kg/m^3)"),

      text("bonds.law", case_field<&C::bonds, &B::law>(), bond_law_names(), law_help()),
      number("bonds.gap", case_field<&C::bonds, &B::gap>(), {0, kLengthMax}, "dGap (m), Eq. 12")
          .by_default("0.01 d")
          .written_when(not_cubic_packing)
          .accepted_when(not_cubic_packing, kNotCubic),
      number("bonds.target_cn", case_field<&C::bonds, &B::target_cn>(), {0, 100, true},
             "instead of bonds.gap: the contact number CN wanted")
          .by_default("none")
          .written_when(not_cubic_packing)
          .accepted_when(not_cubic_packing, kNotCubic),
      text("bonds.pairs", case_field<&C::bonds, &B::pairs>(), {},
           "file: instead of Eq. 12, the bonds as a CSV file of particle id pairs (i, j per "
           "line, 0-based in the packing file's order), relative to the case file")
          .by_default("none (bonds by Eq. 12)")
          .written_when(given_pairs)
          .accepted_when(file_packing, "packing.type = \"file\""),
      number("bonds.kn", case_field<&C::bonds, &B::kn>(), kStiffness, "normal stiffness kn (N/m)"),
      number("bonds.ks_ratio", case_field<&C::bonds, &B::ks_ratio>(), kBondStiffnessRatio,
             "shear stiffness ratio ks/kn (negative: dlsm only)"),
      number("bonds.dwr", case_field<&C::bonds, &B::dwr>(), {0, 1},
             "sub-spring spacing factor dWR, Eq. 1"),
      text("bonds.shear_lever", case_field<&C::bonds, &B::shear_lever>(), {"mid_gap", "radius"},
           "lever arms of Eq. 11"),
      text("bonds.dlsm_shear", case_field<&C::bonds, &B::dlsm_shear>(), {"energy", "pair"},
           "dlsm: the reading of Eq. 28 (docs/dlsm.md), energy (forces the gradient of the "
           "bond's energy, symmetric K) or pair (ks u_s on the bond's two particles only, "
           "non-symmetric K)")
          .written_when([](const CaseConfig& c) { // the dlsm's, or not the default (refused)
            return c.bonds.law == "dlsm" || c.bonds.dlsm_shear != BondsConfig{}.dlsm_shear;
          }),
      text("bonds.rattlers", case_field<&C::bonds, &B::rattlers>(), {"remove", "error"},
           "particles with fewer than 2 bonds: removed (repeatedly) or an error"),
      text("bonds.floppy", case_field<&C::bonds, &B::floppy>(), {"error", "remove", "zero"},
           "particles in mechanisms the bonds leave (found by the static solver's diagnosis): "
           "an error, removed (repeatedly), or zero: the static answer orthogonal to them"),
      number("bonds.tensile_strength", case_field<&C::bonds, &B::tensile_strength>(), kStrength,
             "explicit runs: tension cut-off of a sub-spring (Pa, docs/breakage.md)")
          .by_default("none (no tension failure)"),
      number("bonds.cohesion", case_field<&C::bonds, &B::cohesion>(), kStrength,
             "explicit runs: Mohr-Coulomb cohesion of a sub-spring (Pa)")
          .by_default("none (no shear failure)"),
      number("bonds.friction_angle", case_field<&C::bonds, &B::friction_angle>(),
             {0, 90, false, true}, "explicit runs: Mohr-Coulomb friction angle (degrees)"),

      text("contacts.enabled", case_field<&C::contacts, &K::enabled>(), {"auto", "yes", "no"},
           "explicit runs: disk-disk contacts (broken bonds' pairs and any disks that meet); "
           "auto: on when bonds can break"),
      number("contacts.kn", case_field<&C::contacts, &K::kn>(), kStiffness,
             "contact normal stiffness (N/m)")
          .by_default("bonds.kn"),
      number("contacts.ks_ratio", case_field<&C::contacts, &K::ks_ratio>(), kStiffnessRatio,
             "contact shear stiffness ratio ks/kn")
          .by_default("bonds.ks_ratio"),
      number("contacts.friction", case_field<&C::contacts, &K::friction>(), kFriction,
             "contact Coulomb friction coefficient"),
      number("contacts.skin", case_field<&C::contacts, &K::skin>(), kLength,
             "contacts' Verlet skin (m); at most 5 mean diameters")
          .by_default("half the mean radius"),

      number("walls.kn", case_field<&C::walls, &WallsConfig::kn>(), kStiffness,
             "disk-wall spring stiffness (N/m); at most 1e10 and at least 1e-6 times bonds.kn")
          .by_default("bonds.kn"),

      number("loads.gravity", case_field<&C::loads, &LoadsConfig::gravity>(), {0, 1e6},
             "gravitational acceleration along -y (m/s^2)"),

      text("test.type", case_field<&C::test, &T::type>(),
           {"ucs", "punch", "cutting", "ucs_failure", "brazilian"}, "loading test"),
      number("test.displacement", case_field<&C::test, &T::displacement>(), {1e-12, kLengthMax},
             "top-wall displacement, downwards (m)"),
      number("test.velocity", case_field<&C::test, &T::velocity>(), {1e-9, kSpeedMax},
             "explicit runs: top-wall speed (m/s)"),
      text("test.plane", case_field<&C::test, &T::plane>(), {"stress", "strain"},
           "ucs of a 3D model: the x and z faces free (stress) or uz fixed on every particle "
           "(strain); punch of a 3D model: strain only")
          .written_when(plane_written),
      number("test.punch_width", case_field<&C::test, &T::punch_width>(), kLength,
             "punch: width of the rigid punch (m)")
          .by_default("W/5"),
      number("test.punch_center", case_field<&C::test, &T::punch_center>(),
             {-kLengthMax, kLengthMax}, "punch: x of the punch's centre (m)")
          .by_default("W/2"),
      list("test.supports", case_field<&C::test, &T::supports>(), {"bottom", "left", "right"},
           "punch: frictionless walls holding the specimen (must include bottom)"),
      number("test.cut_depth", case_field<&C::test, &T::cut_depth>(), kLength,
             "cutting: depth of cut below the block's top (m)")
          .by_default("H/10"),
      number("test.cutter_angle", case_field<&C::test, &T::cutter_angle>(), {0, 80, false, true},
             "cutting: the cutter face's inclination from the vertical (degrees)"),
      number("test.cutter_speed", case_field<&C::test, &T::cutter_speed>(), {0, kSpeedMax, true},
             "cutting: cutter speed along +x (m/s)"),
      number("test.cut_length", case_field<&C::test, &T::cut_length>(), kLength,
             "cutting: distance the cutter's tip travels past the block's left face (m)")
          .by_default("W/2"),
      number("test.max_strain", case_field<&C::test, &T::max_strain>(), {0, 1, true},
             "ucs_failure, brazilian: platen travel over specimen height (diameter) at which "
             "the run stops"),
      number("test.post_peak", case_field<&C::test, &T::post_peak>(), {0, 1, false, true},
             "ucs_failure, brazilian: the run stops once the stress has fallen below this "
             "fraction of its peak"),
      number("test.platen_friction", case_field<&C::test, &T::platen_friction>(), kFriction,
             "ucs_failure, brazilian: Coulomb coefficient of the platens")
          .by_default("0 (ucs_failure), 0.5 (brazilian)"),
      number("test.jaw_width", case_field<&C::test, &T::jaw_width>(), kLength,
             "brazilian: flat jaws this wide (m), centred on the disk, instead of full-width "
             "platens")
          .by_default("full-width platens"),
      text("test.method", case_field<&C::test, &T::method>(), {"explicit", "quasi_static"},
           "ucs_failure, brazilian: the explicit run (bdem explicit) or quasi-static fracture "
           "event by event on the implicit solver (bdem static; CHOLMOD only)"),
      integer("test.max_events", case_field<&C::test, &T::max_events>(), 1, 1000000000,
              "ucs_failure, brazilian with test.method = \"quasi_static\": the run stops after "
              "this many events"),
      integer("test.refactor_rank", case_field<&C::test, &T::refactor_rank>(), 0, 1000000,
              "ucs_failure, brazilian with test.method = \"quasi_static\": an event whose change "
              "of the factor has more columns than this (3 per bond) refactors afresh instead "
              "of updating the factor (0: every event)"),

      number("fem.element_size", case_field<&C::fem, &FemConfig::element_size>(), kDiskLength,
             "compare: FEM element size (m)")
          .by_default("the mean disk diameter"),
      text("fem.element", case_field<&C::fem, &FemConfig::element>(), {"q4", "q8", "q9"},
           "compare: FEM element"),
      text("fem.plane", case_field<&C::fem, &FemConfig::plane>(), {"stress", "strain"},
           "compare: FEM plane stress (Eq. 29-30 constants) or strain (Eq. 31-32)"),

      text("compare.constants", case_field<&C::compare, &CompareConfig::constants>(),
           {"eq29", "fit"},
           "compare: FEM constants from the UCS's Eq. 29-30 readings (eq29) or its central "
           "strain fit (fit: nu_fit, E_fit)"),
      list("compare.lines", case_field<&C::compare, &CompareConfig::lines>(), {},
           "compare: measure lines \"y=VALUE\" (horizontal) or \"x=VALUE\" (vertical), in m")
          .by_default("[\"y=H/2\", \"x=W/4\"] of the specimen")
          .written_when(has_lines),

      text("solver.type", case_field<&C::solver, &SolverConfig::type>(),
           {"auto", "cholmod", "petsc"},
           "linear solver backend: auto (CHOLMOD or PETSc, chosen from the model's size and "
           "CHOLMOD's predicted factor; summary.json's solver_choice says which and why), "
           "cholmod (direct) or petsc (CG + multigrid by default; PETSc options through --petsc "
           "or PETSC_OPTIONS)"),
      text("solver.ordering", case_field<&C::solver, &SolverConfig::ordering>(),
           {"geometric", "nested_dissection", "amd", "cholmod"},
           "fill-reducing ordering of the particle graph (cholmod; petsc ignores it)"),
      text("solver.operator", case_field<&C::solver, &SolverConfig::operator_>(),
           {"assembled", "matrix-free"},
           "petsc with bonds.law = \"dlsm\" (energy reading): K assembled, or applied by the law's "
           "action with a preconditioner from the pairwise springs (docs/dlsm.md)")
          .written_when(
              [](const CaseConfig& c) { return c.solver.operator_ != SolverConfig{}.operator_; }),

      number("explicit.damping", case_field<&C::explicit_, &X::damping>(), {0, 1, false, true},
             "Cundall local damping"),
      text("explicit.start", case_field<&C::explicit_, &X::start>(), {"rest", "static"},
           "explicit runs with segment walls (cutting, ucs_failure, brazilian): begin at rest "
           "or from the static equilibrium under the loads at time 0"),
      number("explicit.safety", case_field<&C::explicit_, &X::safety>(), {0, 1, true},
             "time step as a fraction of the stability limit"),
      number("explicit.dt", case_field<&C::explicit_, &X::dt>(), {1e-20, 1e3},
             "time step (s); refused above the stability limit")
          .by_default("safety x limit"),
      number("explicit.tolerance", case_field<&C::explicit_, &X::tolerance>(),
             {1e-15, 1, false, true},
             "static when unbalanced-force ratio and KE/energy fall below it"),
      integer("explicit.max_steps", case_field<&C::explicit_, &X::max_steps>(), 1, 1000000000000,
              "step cap"),
  };
  std::vector<CaseKey> keys(entries.begin(), entries.end());
  // What the reader and the writer rely on: "section.name" paths, each once, a section's keys
  // together (to_toml writes a section's header once), a stated default for optional keys.
  std::set<std::string> paths, closed_sections;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const CaseKey& key = keys[k];
    if (std::count(key.path.begin(), key.path.end(), '.') != 1 || !paths.insert(key.path).second)
      throw std::logic_error("case key table: bad or repeated path " + key.path);
    if (k > 0 && keys[k - 1].section() != key.section()) {
      closed_sections.insert(keys[k - 1].section());
      if (closed_sections.count(key.section()))
        throw std::logic_error("case key table: section " + key.section() + " is split");
    }
    if (key.is_optional() && key.default_text.empty())
      throw std::logic_error("case key table: " + key.path + " is optional: say its default");
  }
  return keys;
}

} // namespace

const std::vector<CaseKey>& case_key_table() {
  static const std::vector<CaseKey> keys = build_table();
  return keys;
}

const CaseKey* find_case_key(const std::string& path) {
  const auto& keys = case_key_table();
  const auto it =
      std::find_if(keys.begin(), keys.end(), [&](const CaseKey& k) { return k.path == path; });
  return it == keys.end() ? nullptr : &*it;
}

} // namespace bdem
