#include "solvers/solver_choice.hpp"

#include <cstdio>

namespace bdem {
namespace {

std::string num(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3g", v);
  return s;
}

std::string gb(double bytes) {
  return num(bytes / 1e9) + " GB";
}

SolverChoice pick(const char* chosen, std::string why) {
  SolverChoice c;
  c.chosen = chosen;
  c.why = std::move(why);
  return c;
}

} // namespace

bool direct_by_size(double unknowns, int dim, const SolverCostModel& m) {
  return unknowns < (dim == 3 ? m.direct_below_unknowns_3d : m.direct_below_unknowns_2d);
}

SolverChoice choose_solver(const SolverChoiceInput& in, const SolverCostModel& m) {
  const std::string n = num(in.unknowns) + " unknowns";
  // (A case the PETSc path cannot take is then refused by it, naming the key.)
  if (in.distributed)
    return pick("petsc", "under mpirun only PETSc solves (CHOLMOD runs on one process)");
  if (!in.petsc_refusal.empty())
    return pick("cholmod", "the PETSc path cannot take this case: " + in.petsc_refusal);
  if (direct_by_size(in.unknowns, in.dim, m))
    return pick("cholmod",
                n + ", below " +
                    num(in.dim == 3 ? m.direct_below_unknowns_3d : m.direct_below_unknowns_2d) +
                    ": CHOLMOD's factor is cheap");
  const bool analysed = in.factor_flops >= 0 && in.factor_nnz >= 0;
  const double iterative_from =
      in.dim == 3 ? m.iterative_from_unknowns_3d : m.iterative_from_unknowns_2d;
  // A sweep's many solves make its analysis worth while in 2D; in 3D the assembly it needs
  // costs more than the matrix-free solves (SolverCostModel).
  if (!analysed && (in.solves <= 1 || in.dim == 3) && in.unknowns >= iterative_from)
    return pick("petsc", n + ", from " + num(iterative_from) +
                             " on PETSc's multigrid solves one system faster than CHOLMOD "
                             "factors it");
  if (!analysed) return {}; // analyse with CHOLMOD, then choose
  const double factor_bytes = m.factor_bytes_per_entry * in.factor_nnz;
  const std::string factor = "predicted factor " + num(in.factor_flops) + " flop, " +
                             num(in.factor_nnz) + " entries (" + gb(factor_bytes) + ")";
  if (in.memory_bytes > 0 && factor_bytes > m.factor_memory_fraction * in.memory_bytes)
    return pick("petsc", factor + " > " + num(m.factor_memory_fraction) + " of the " +
                             gb(in.memory_bytes) + " available");
  const double solves = in.solves > 1 ? static_cast<double>(in.solves) : 1.0;
  SolverChoice c;
  c.cholmod_seconds = solves * (in.factor_flops / m.cholmod_flop_rate +
                                in.factor_nnz * m.cholmod_seconds_per_entry);
  c.petsc_seconds = solves * in.unknowns *
                    (in.dim == 3 ? m.petsc_seconds_per_unknown_3d : m.petsc_seconds_per_unknown_2d);
  const bool direct = c.cholmod_seconds <= c.petsc_seconds;
  c.chosen = direct ? "cholmod" : "petsc";
  c.why = factor + ", " + n + (solves > 1 ? ", " + num(solves) + " solves" : "") + ": predicted " +
          num(c.cholmod_seconds) + " s by CHOLMOD " + (direct ? "<=" : ">") + " " +
          num(c.petsc_seconds) + " s by PETSc";
  return c;
}

} // namespace bdem
