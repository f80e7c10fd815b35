#pragma once
// The PETSc options of bdem's solver objects. The static solve's KSP, its PC and its matrix take
// their options under the prefix bdem_ (-bdem_ksp_type, -bdem_pc_type, -bdem_mat_type, ...; the
// mechanism check's KSP under bdem_probe_, the multigrid's eigenvalue estimate under
// bdem_esteig_, bdem's own switches as -bdem_particle_mg and -bdem_mechanism_check), so that they
// can be told apart from the options of any other PETSc object in the program. The same options
// without the prefix, as bdem took them before it had one (--petsc "-ksp_rtol 1e-12",
// PETSC_OPTIONS, tests and scripts), still reach them: while bdem's objects read their options,
// UnprefixedOptions puts every such option under the prefix too, unless it is given there.
#include <petscksp.h>

#include <string>
#include <vector>

namespace bdem {

inline constexpr const char* kSolverPrefix = "bdem_";

/// Alive around every call that lets PETSc read options (configuration, set-up, solve): every
/// option named like an option of a solver object (ksp_, pc_, mg_, mat_, sub_...) without the
/// prefix is also in the database with it, unless that name is given; on leaving, those copies go
/// and an original whose copy was used is marked used, so that PETSc's own -options_left report
/// stays true.
class UnprefixedOptions {
public:
  UnprefixedOptions();
  ~UnprefixedOptions();
  UnprefixedOptions(const UnprefixedOptions&) = delete;
  UnprefixedOptions& operator=(const UnprefixedOptions&) = delete;

  /// After the first solve, when every option that applies has been read: a misspelt option
  /// (-ksp_rtoll, -bdem_ksp_rtoll) or one for a component not in use (-pc_factor_* without a
  /// factorisation) would be ignored without a word, and the run would not be the one asked
  /// for. Throws SolverOptionError naming them; -options_left false (PETSc's own switch for its
  /// report at exit) makes them a warning. An unprefixed option counts as used when its prefixed
  /// spelling was.
  void refuse_unused() const;

private:
  struct Pair {
    std::string plain, prefixed; ///< "-ksp_rtol", "-bdem_ksp_rtol"
    bool copied;                 ///< the prefixed one is our copy (else the user gave both)
  };
  std::vector<Pair> pairs_;
};

/// The static solve's KSP under the prefix: CG to ||b - K x|| <= 1e-10 ||b|| (the true residual,
/// unless -bdem_ksp_norm_type says otherwise), at most 10000 iterations, preconditioned by the
/// particle multigrid (PCBDEMPMG; PCGAMG under -bdem_particle_mg 0), then the user's options.
/// Returns what summary.json's `ordering` says of it: "cg+mg/gamg" for the defaults.
std::string configure_solver(KSP ksp);

/// A boolean switch of bdem's under the prefix (-bdem_<name>), `fallback` if not given.
bool solver_switch(const char* name, bool fallback);

} // namespace bdem
