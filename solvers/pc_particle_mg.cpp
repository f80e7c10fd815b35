// The particle multigrid as a PETSc PC type (PCRegister), so that -bdem_pc_type bdempmg picks it
// like any other preconditioner. It is a PCMG whose levels it builds at every set-up, the way
// PCGAMG is one: its creator makes the PC a PCMG, keeps PCMG's methods and puts its own set-up,
// view and destroy in front of them. Implementing a PC type needs PETSc's private PC header
// (the methods table), as PETSc's own types do.
#include <petsc/private/pcimpl.h>

#include <exception>
#include <string>

#include "parallel/petsc_check.hpp"
#include "solvers/particle_multigrid.hpp"

namespace bdem {
namespace {

// PCMG's methods that ours call, and what the last set-up built.
struct Context {
  PetscErrorCode (*mg_setup)(PC) = nullptr;
  PetscErrorCode (*mg_reset)(PC) = nullptr;
  PetscErrorCode (*mg_destroy)(PC) = nullptr;
  PetscErrorCode (*mg_view)(PC, PetscViewer) = nullptr;
  ParticleMultigridInfo info;
  PetscBool built = PETSC_FALSE;
};
constexpr const char* kContextKey = "bdem_particle_mg_context";

Context* context_of(PC pc) {
  PetscObject c = nullptr;
  if (PetscObjectQuery(reinterpret_cast<PetscObject>(pc), kContextKey, &c) || !c) return nullptr;
  void* p = nullptr;
  if (PetscContainerGetPointer(reinterpret_cast<PetscContainer>(c), &p)) return nullptr;
  return static_cast<Context*>(p);
}

// The levels for pc->pmat: the hierarchy, then the smoother and the coarse solve on it.
void build_levels(PC pc, Context& ctx) {
  const char* prefix = nullptr;
  petsc_check(PCGetOptionsPrefix(pc, &prefix), "PCGetOptionsPrefix");
  const std::string p = prefix ? prefix : "";
  ParticleHierarchy h = particle_hierarchy(pc->pmat, p + "esteig_");
  ctx.info = h.info;
  petsc_check(PCMGSetInterpolation(pc, 1, h.P), "PCMGSetInterpolation");
  KSP coarse = nullptr, smoother = nullptr;
  petsc_check(PCMGGetCoarseSolve(pc, &coarse), "PCMGGetCoarseSolve");
  petsc_check(KSPSetOperators(coarse, h.Ac, h.Ac), "KSPSetOperators");
  petsc_check(KSPSetType(coarse, KSPPREONLY), "KSPSetType");
  PC cpc = nullptr;
  petsc_check(KSPGetPC(coarse, &cpc), "KSPGetPC");
  petsc_check(PCSetType(cpc, PCGAMG), "PCSetType");
  petsc_check(PCMGGetSmoother(pc, 1, &smoother), "PCMGGetSmoother");
  petsc_check(KSPSetType(smoother, KSPCHEBYSHEV), "KSPSetType");
  // GAMG's bounds for its own levels: [0.1, 1.1] times the estimate.
  petsc_check(KSPChebyshevSetEigenvalues(smoother, 1.1 * ctx.info.emax, 0.1 * ctx.info.emax),
              "KSPChebyshevSetEigenvalues");
  petsc_check(KSPSetTolerances(smoother, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, 2),
              "KSPSetTolerances");
  PC spc = nullptr;
  petsc_check(KSPGetPC(smoother, &spc), "KSPGetPC");
  petsc_check(PCSetType(spc, PCJACOBI), "PCSetType");
  petsc_check(MatDestroy(&h.P), "MatDestroy"); // the levels hold their own references
  petsc_check(MatDestroy(&h.Ac), "MatDestroy");
}

// Our aggregates are aggressive already: GAMG's first level on the coarse matrix squares no
// graph. PETSc 3.18 reads this from the options at set-up whatever PCGAMGSetAggressiveLevels
// said, so it goes into the options for PCMG's set-up (unless the user's are there) and out after.
class CoarseGraphNotSquared {
public:
  explicit CoarseGraphNotSquared(PC pc) {
    KSP coarse = nullptr;
    const char* prefix = nullptr;
    petsc_check(PCMGGetCoarseSolve(pc, &coarse), "PCMGGetCoarseSolve");
    petsc_check(KSPGetOptionsPrefix(coarse, &prefix), "KSPGetOptionsPrefix");
    const std::string p = std::string("-") + (prefix ? prefix : "");
    name_ = p + "pc_gamg_square_graph";
    PetscBool square = PETSC_FALSE, aggressive = PETSC_FALSE;
    petsc_check(PetscOptionsHasName(nullptr, nullptr, name_.c_str(), &square), "options");
    petsc_check(PetscOptionsHasName(nullptr, nullptr, (p + "pc_gamg_aggressive_coarsening").c_str(),
                                    &aggressive),
                "options");
    set_ = !square && !aggressive;
    if (set_) petsc_check(PetscOptionsSetValue(nullptr, name_.c_str(), "0"), "options");
  }
  ~CoarseGraphNotSquared() {
    if (set_) PetscOptionsClearValue(nullptr, name_.c_str());
  }
  CoarseGraphNotSquared(const CoarseGraphNotSquared&) = delete;
  CoarseGraphNotSquared& operator=(const CoarseGraphNotSquared&) = delete;

private:
  std::string name_;
  bool set_ = false;
};

// Every set-up builds the levels again for the matrix's values (a refill keeps the structure,
// not the hierarchy), as a fresh PCMG would: PCMG's own state is reset first, as GAMG does.
PetscErrorCode PCSetUp_ParticleMG(PC pc) {
  PetscFunctionBegin;
  Context* ctx = context_of(pc);
  PetscCheck(ctx, PetscObjectComm(reinterpret_cast<PetscObject>(pc)), PETSC_ERR_PLIB,
             "bdempmg: the PC lost its context");
  if (pc->setupcalled) {
    PetscCall(ctx->mg_reset(pc));
    pc->setupcalled = 0;
  }
  ctx->built = PETSC_FALSE;
  std::string failure;
  try { // bdem's code throws; nothing may unwind through PETSc's frames
    build_levels(pc, *ctx);
    const CoarseGraphNotSquared not_squared(pc);
    PetscCall(ctx->mg_setup(pc));
  } catch (const std::exception& e) {
    failure = e.what();
  }
  PetscCheck(failure.empty(), PetscObjectComm(reinterpret_cast<PetscObject>(pc)), PETSC_ERR_LIB,
             "%s", failure.c_str());
  ctx->built = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode PCView_ParticleMG(PC pc, PetscViewer viewer) {
  PetscFunctionBegin;
  Context* ctx = context_of(pc);
  PetscBool ascii = PETSC_FALSE;
  PetscCall(
      PetscObjectTypeCompare(reinterpret_cast<PetscObject>(viewer), PETSCVIEWERASCII, &ascii));
  if (ascii && ctx && ctx->built)
    PetscCall(PetscViewerASCIIPrintf(
        viewer,
        "  bdem particle multigrid: %ld aggregates, %ld coarse rows, %ld dropped mode columns, "
        "emax(D^-1 A) %g\n",
        ctx->info.aggregates, ctx->info.coarse_rows, ctx->info.dropped_columns,
        static_cast<double>(ctx->info.emax)));
  if (ctx) PetscCall(ctx->mg_view(pc, viewer));
  PetscFunctionReturn(0);
}

PetscErrorCode PCDestroy_ParticleMG(PC pc) {
  PetscFunctionBegin;
  Context* ctx = context_of(pc);
  if (ctx) PetscCall(ctx->mg_destroy(pc));
  // A PCSetType to another type keeps the object: the context goes with our type.
  PetscCall(PetscObjectCompose(reinterpret_cast<PetscObject>(pc), kContextKey, nullptr));
  PetscFunctionReturn(0);
}

PetscErrorCode PCCreate_ParticleMG(PC pc) {
  PetscFunctionBegin;
  PetscCall(PCSetType(pc, PCMG));
  PetscCall(PetscObjectChangeTypeName(reinterpret_cast<PetscObject>(pc), PCBDEMPMG));
  Context* ctx = nullptr;
  PetscCall(PetscNew(&ctx));
  ctx->mg_setup = pc->ops->setup;
  ctx->mg_reset = pc->ops->reset;
  ctx->mg_destroy = pc->ops->destroy;
  ctx->mg_view = pc->ops->view;
  PetscContainer c = nullptr;
  PetscCall(PetscContainerCreate(PetscObjectComm(reinterpret_cast<PetscObject>(pc)), &c));
  PetscCall(PetscContainerSetPointer(c, ctx));
  PetscCall(PetscContainerSetUserDestroy(c, PetscContainerUserDestroyDefault));
  PetscCall(PetscObjectCompose(reinterpret_cast<PetscObject>(pc), kContextKey,
                               reinterpret_cast<PetscObject>(c)));
  PetscCall(PetscContainerDestroy(&c));
  pc->ops->setup = PCSetUp_ParticleMG;
  pc->ops->view = PCView_ParticleMG;
  pc->ops->destroy = PCDestroy_ParticleMG;
  PetscCall(PCMGSetLevels(pc, 2, nullptr));
  PetscCall(PCMGSetGalerkin(pc, PC_MG_GALERKIN_NONE));
  PetscFunctionReturn(0);
}

} // namespace

void register_particle_multigrid() {
  static bool done = false;
  if (done) return;
  petsc_check(PCRegister(PCBDEMPMG, PCCreate_ParticleMG), "PCRegister");
  done = true;
}

bool particle_multigrid_info(PC pc, ParticleMultigridInfo& info) {
  PetscBool ours = PETSC_FALSE;
  petsc_check(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCBDEMPMG, &ours),
              "PCGetType");
  const Context* ctx = ours ? context_of(pc) : nullptr;
  if (!ctx || !ctx->built) return false;
  info = ctx->info;
  return true;
}

} // namespace bdem
