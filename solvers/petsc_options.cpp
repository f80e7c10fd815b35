#include "solvers/petsc_options.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <set>
#include <sstream>
#include <utility>

#include "parallel/petsc_check.hpp"
#include "parallel/petsc_runtime.hpp"
#include "solvers/LinearSolver.hpp"
#include "solvers/particle_multigrid.hpp"
#include "solvers/petsc_system.hpp"

namespace bdem {
namespace {

// Options (without the dash) that belong to the static solve's objects when given without the
// prefix: the KSP's, the PC's and its levels', the matrix's (and its factors'), the sub-solvers'.
bool solver_option(const std::string& name) {
  for (const char* start : {"ksp_", "pc_", "mg_", "mat_", "sub_"})
    if (name.rfind(start, 0) == 0) return true;
  return false;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Every option in the database, "-name" and its value ("" for none), read without marking any of
// them used (PetscOptionsGetAll; a key is a dash and a letter, as PetscOptionsInsertString has
// it, and the words after it are its value).
std::vector<std::pair<std::string, std::string>> all_options() {
  char* text = nullptr;
  petsc_check(PetscOptionsGetAll(nullptr, &text), "PetscOptionsGetAll");
  std::istringstream s(text ? text : "");
  petsc_check(PetscFree(text), "PetscFree");
  std::vector<std::pair<std::string, std::string>> all;
  for (std::string t; s >> t;) {
    PetscBool key = PETSC_FALSE;
    petsc_check(PetscOptionsValidKey(t.c_str(), &key), "PetscOptionsValidKey");
    if (key)
      all.emplace_back(t, "");
    else if (!all.empty())
      all.back().second += (all.back().second.empty() ? "" : " ") + t;
  }
  return all;
}

} // namespace

UnprefixedOptions::UnprefixedOptions() {
  petsc_ensure_initialized();
  const auto all = all_options();
  std::set<std::string> names;
  for (const auto& [name, value] : all)
    names.insert(lower(name));
  const std::string dash_prefix = std::string("-") + kSolverPrefix;
  for (const auto& [name, value] : all) {
    const std::string bare = name.substr(1);
    if (lower(name).rfind(dash_prefix, 0) == 0 || !solver_option(lower(bare))) continue;
    const std::string prefixed = dash_prefix + bare;
    const bool given = names.count(lower(prefixed)) > 0; // the prefixed spelling wins
    if (!given)
      petsc_check(
          PetscOptionsSetValue(nullptr, prefixed.c_str(), value.empty() ? nullptr : value.c_str()),
          "PetscOptionsSetValue");
    pairs_.push_back({name, prefixed, !given});
  }
}

UnprefixedOptions::~UnprefixedOptions() {
  if (!petsc_alive()) return;
  for (const Pair& p : pairs_) {
    PetscBool used = PETSC_FALSE, found = PETSC_FALSE;
    PetscOptionsUsed(nullptr, p.prefixed.c_str() + 1, &used);
    if (used) PetscOptionsHasName(nullptr, nullptr, p.plain.c_str(), &found); // marks it used
    if (p.copied) PetscOptionsClearValue(nullptr, p.prefixed.c_str());
  }
}

void UnprefixedOptions::refuse_unused() const {
  const std::vector<std::string> left = petsc_unused_options();
  std::set<std::string> unused_names;
  const auto name_of = [](const std::string& entry) {
    return lower(entry.substr(0, entry.find(' ')));
  };
  for (const auto& entry : left)
    unused_names.insert(name_of(entry));
  std::vector<std::string> unused;
  for (const auto& entry : left) {
    const std::string name = name_of(entry);
    bool skip = false;
    for (const Pair& p : pairs_) {
      if (p.copied && lower(p.prefixed) == name) skip = true; // the original speaks for it
      if (lower(p.plain) == name && !unused_names.count(lower(p.prefixed))) skip = true;
    }
    if (!skip) unused.push_back(entry);
  }
  if (unused.empty()) return;
  PetscBool strict = PETSC_TRUE, given = PETSC_FALSE;
  petsc_check(PetscOptionsGetBool(nullptr, nullptr, "-options_left", &strict, &given), "options");
  std::string list;
  for (const auto& o : unused)
    list += (list.empty() ? "" : ", ") + o;
  const std::string msg = "PETSc never used " + count_of(unused.size(), "option") + ": " + list +
                          " (misspelt, or for a solver part not in use; -help lists them)";
  if (given && !strict) {
    PetscMPIInt rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (rank == 0) std::fprintf(stderr, "bdem: warning: %s\n", msg.c_str());
    return;
  }
  throw SolverOptionError(msg);
}

bool solver_switch(const char* name, bool fallback) {
  PetscBool value = fallback ? PETSC_TRUE : PETSC_FALSE;
  const std::string option = std::string("-") + name;
  petsc_check(PetscOptionsGetBool(nullptr, kSolverPrefix, option.c_str(), &value, nullptr),
              "options");
  return value;
}

std::string configure_solver(KSP ksp) {
  petsc_check(KSPSetOptionsPrefix(ksp, kSolverPrefix), "KSPSetOptionsPrefix");
  petsc_check(KSPSetType(ksp, KSPCG), "KSPSetType");
  PC pc = nullptr;
  petsc_check(KSPGetPC(ksp, &pc), "KSPGetPC");
  // The default preconditioner, unless -bdem_pc_type names one (gamg: GAMG on every level).
  register_particle_multigrid();
  petsc_check(PCSetType(pc, solver_switch("particle_mg", true) ? PCBDEMPMG : PCGAMG), "PCSetType");
  petsc_check(KSPSetTolerances(ksp, 1e-10, PETSC_DEFAULT, PETSC_DEFAULT, 10000),
              "KSPSetTolerances");
  petsc_check(KSPSetFromOptions(ksp), "KSPSetFromOptions");
  // PCMG (and so bdempmg and GAMG) smooths the finest level on the KSP's operator by default.
  // With an operator that is not the preconditioner's matrix (factor_operator's shell) that is
  // the expensive one: each cycle would apply it four times besides the Krylov iteration's once.
  // The smoothers, their Jacobi diagonal and their eigenvalue bounds are the preconditioner
  // matrix's, so they smooth it (-bdem_pc_use_amat 1 asks for the operator). An assembled
  // solve has one matrix for both, and nothing changes there.
  PetscBool use_amat_given = PETSC_FALSE;
  petsc_check(PetscOptionsHasName(nullptr, kSolverPrefix, "-pc_use_amat", &use_amat_given),
              "options");
  if (!use_amat_given) petsc_check(PCSetUseAmat(pc, PETSC_FALSE), "PCSetUseAmat");
  // CG's default test is on the preconditioned residual, whose size depends on the
  // preconditioner; the true residual makes rtol mean ||b - A x|| <= rtol ||b||.
  PetscBool is_cg = PETSC_FALSE, norm_given = PETSC_FALSE;
  petsc_check(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(ksp), KSPCG, &is_cg),
              "KSPGetType");
  petsc_check(PetscOptionsHasName(nullptr, kSolverPrefix, "-ksp_norm_type", &norm_given),
              "options");
  if (is_cg && !norm_given)
    petsc_check(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
  KSPType kt = nullptr;
  PCType pt = nullptr;
  petsc_check(KSPGetType(ksp, &kt), "KSPGetType");
  petsc_check(PCGetType(pc, &pt), "PCGetType");
  PetscBool particle_mg = PETSC_FALSE;
  petsc_check(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCBDEMPMG, &particle_mg),
              "PCGetType");
  return std::string(kt ? kt : "?") + "+" + (particle_mg ? "mg/gamg" : pt ? pt : "?");
}

} // namespace bdem
