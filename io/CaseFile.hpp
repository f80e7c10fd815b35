#pragma once
// Case files: TOML, every key known and checked. A case names its parts (packing, bonds, walls,
// test, solver); `--set key=value` overrides any key before checking, with the same rules.
// The structs below hold each key's value and default; the table of io/CaseKeys.hpp gives its
// path, range and help, and reads, writes and lists them.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace bdem {

/// Bad input: the message names the file (or the --set), the key, and what is wrong.
struct CaseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PackingConfig {
  std::string type = "triangle"; ///< "triangle", "random", "file" or "cubic" (3D)
  int N = 20;
  int rows = 0; ///< 0: same as N
  double diameter = 20;
  double density = 2700;
  // random
  double width = 2000, height = 2000;
  double rmin = 5.2767, rmax = 10.5533; ///< mean diameter 15.83 m, Rmax/Rmin = 2
  long seed = 1;
  double fraction = 0.825;
  // cubic (3D): spheres along x, y and z on a simple cubic lattice of spacing `diameter`
  int nx = 10, ny = 10, nz = 10;
  // file
  std::string file; ///< CSV (x, y, r) or a result.h5; relative to the case file's folder
  bool operator==(const PackingConfig&) const = default;
};

struct BondsConfig {
  std::string law = "bonded_disk"; ///< the force law (model/), by its registered name
  std::optional<double> gap;       ///< dGap (m); default 0.01 * diameter
  std::optional<double> target_cn; ///< instead of gap: the contact number wanted
  std::string pairs; ///< instead of Eq. 12: a CSV file of bonded id pairs; empty: Eq. 12
  double kn = 1e9;
  double ks_ratio = 0;
  double dwr = 0;
  std::string shear_lever = "mid_gap"; ///< or "radius" (Eq. 11's literal lever arms)
  std::string dlsm_shear = "energy";   ///< law "dlsm": Eq. 28's reading, "energy" or "pair"
  std::string rattlers = "remove";     ///< particles held by fewer than 2 bonds: remove or error
  std::string floppy = "error";        ///< mechanisms after that: "error", "remove" or "zero"
  // Strength, for explicit runs (model/BondLaw.hpp, docs/breakage.md); unset: unbreakable.
  std::optional<double> tensile_strength; ///< Pa
  std::optional<double> cohesion;         ///< Pa
  double friction_angle = 0;              ///< degrees
  bool breakable() const { return tensile_strength || cohesion; }
  bool operator==(const BondsConfig&) const = default;
};

/// Contacts of explicit runs (interactions/disk_contact.hpp): broken bonds' pairs and any disks
/// that meet without a bond.
struct ContactsConfig {
  std::string enabled = "auto";   ///< "auto" (when bonds can break), "yes" or "no"
  std::optional<double> kn;       ///< default bonds.kn
  std::optional<double> ks_ratio; ///< default bonds.ks_ratio
  double friction = 0.5;          ///< Coulomb coefficient
  std::optional<double> skin;     ///< Verlet skin (m), default half the mean radius
  bool operator==(const ContactsConfig&) const = default;
};

struct WallsConfig {
  std::optional<double> kn; ///< default: bonds.kn
  bool operator==(const WallsConfig&) const = default;
};

struct LoadsConfig {
  double gravity = 0; ///< m/s^2, along -y: every disk's weight (static and explicit runs)
  bool operator==(const LoadsConfig&) const = default;
};

struct TestConfig {
  std::string type = "ucs";
  double displacement = 0.01; ///< top-wall displacement, downwards (m)
  double velocity = 0.001;    ///< explicit runs: top-wall speed until displacement (m/s)
  /// UCS of a 3D model: "stress" (the x and z faces free) or "strain" (uz fixed everywhere)
  std::string plane = "stress";
  // punch
  std::optional<double> punch_width;              ///< default: a fifth of the specimen's width
  std::optional<double> punch_center;             ///< default: the specimen's middle
  std::vector<std::string> supports = {"bottom"}; ///< frictionless walls: bottom, left, right
  // cutting (explicit runs; paper Sec. 3.4, Fig. 16)
  std::optional<double> cut_depth;  ///< depth of cut below the block's top (m), default H/10
  double cutter_angle = 30;         ///< the cutter face's inclination from the vertical (degrees)
  double cutter_speed = 3;          ///< m/s, along +x
  std::optional<double> cut_length; ///< how far the tip travels past the block's left face (m),
                                    ///< default W/2
  // strength tests driven past the peak (explicit runs): ucs_failure, brazilian
  double max_strain = 0.05; ///< stop when the platens' travel over the specimen's height
                            ///< (diameter) reaches this
  double post_peak = 0.5;   ///< stop once the stress has fallen below this fraction of its peak
  /// Coulomb coefficient of the platens; default 0 for ucs_failure (frictionless ends), 0.5 for
  /// brazilian (a disk pressed at two points is neutral to rolling; friction holds it)
  std::optional<double> platen_friction;
  /// brazilian: flat jaws this wide (m), centred on the disk, instead of full-width platens, so
  /// the load goes in near the vertical diameter whatever disks form the rim
  std::optional<double> jaw_width;
  /// ucs_failure, brazilian: "explicit" (the dynamic run, the default) or "quasi_static" (event
  /// by event on the implicit solver: statics/SequentiallyLinear.hpp, bdem static)
  std::string method = "explicit";
  long max_events = 100000; ///< quasi_static: stop after this many events (bonds breaking)
  /// quasi_static: an event whose change of the factor has more columns than this (3 per bond)
  /// refactors afresh instead of updating the factor; 0: every event refactors
  long refactor_rank = 48;
  bool operator==(const TestConfig&) const = default;
};

struct ExplicitConfig {
  double damping = 0.5; ///< Cundall local damping
  /// "rest" (default) or "static": tests with segment walls begin from the static equilibrium
  /// under the loads at time 0, found by the implicit solver
  std::string start = "rest";
  double safety = 0.8;      ///< fraction of the stability limit taken as dt
  std::optional<double> dt; ///< user time step (refused above the limit)
  double tolerance = 1e-6;  ///< static when unbalanced-force ratio and KE/energy fall below it
  long max_steps = 2000000; ///< stop here if not static by then (reported)
  bool operator==(const ExplicitConfig&) const = default;
};

struct FemConfig {
  std::optional<double> element_size; ///< default: the mean disk diameter
  std::string element = "q9";         ///< q4, q8 or q9
  std::string plane = "stress";       ///< or "strain" (constants through Eq. 31-32)
  bool operator==(const FemConfig&) const = default;
};

struct CompareConfig {
  std::vector<std::string> lines; ///< "y=VALUE" or "x=VALUE" (m); empty: y = H/2 and x = W/4
  std::string constants = "eq29"; ///< or "fit": nu_fit and E_fit of the UCS
  bool operator==(const CompareConfig&) const = default;
};

struct SolverConfig {
  /// "auto" (CHOLMOD or PETSc, chosen per model: drivers/solver_pick), "cholmod" or "petsc".
  std::string type = "auto";
  std::string ordering = "geometric";
  /// "assembled" (K assembled and handed to the backend) or "matrix-free" (the DLSM's K by its
  /// action, PETSc's CG on it preconditioned on a pairwise stand-in; statics/matrix_free_solve).
  std::string operator_ = "assembled";
  bool operator==(const SolverConfig&) const = default;
};

struct CaseConfig {
  std::string file; ///< as given
  std::string name; ///< file stem
  PackingConfig packing;
  BondsConfig bonds;
  WallsConfig walls;
  ContactsConfig contacts;
  LoadsConfig loads;
  TestConfig test;
  SolverConfig solver;
  ExplicitConfig explicit_;
  FemConfig fem;
  CompareConfig compare;

  /// Default dGap: 1% of the (mean) diameter.
  double dgap() const {
    return bonds.gap.value_or(
        0.01 * (packing.type == "random" ? packing.rmin + packing.rmax : packing.diameter));
  }
  double wall_kn() const { return walls.kn.value_or(bonds.kn); }
  bool contacts_on() const {
    return contacts.enabled == "yes" || (contacts.enabled == "auto" && bonds.breakable());
  }
  int rows() const { return packing.rows > 0 ? packing.rows : packing.N; }
};

/// Reads and checks a case file; `overrides` are "key=value" strings (TOML values; a bare word is
/// taken as a string).
CaseConfig load_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// The same from TOML text (for tests and generated cases); `origin` names it in messages.
CaseConfig parse_case(const std::string& toml_text, const std::string& origin,
                      const std::vector<std::string>& overrides = {});

/// The case as a complete TOML case file (every key written out; packing.file made absolute):
/// parse_case(to_toml(c)) gives c back. Generated cases (`bdem calibrate`) are written this way.
std::string to_toml(const CaseConfig& c, const std::string& header_comment = "");

/// A measure line "y=VALUE" or "x=VALUE": axis 'y' (horizontal line) or 'x' (vertical).
bool parse_measure_line(const std::string& spec, char& axis, double& value);

/// Every key a case file may hold, one a line: its help, range or allowed values, and default
/// (the list `bdem static --help` prints).
std::string case_keys_help();

/// Refuses (CaseError naming `what`) a path that is missing, unreadable, a directory, a device, a
/// FIFO or a socket: such a path would read as an empty case, block, or never end.
void require_regular_file(const std::string& path, const std::string& what);

} // namespace bdem
