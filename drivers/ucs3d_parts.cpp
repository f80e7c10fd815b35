#include "drivers/ucs3d_parts.hpp"

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "drivers/build_model.hpp"
#include "drivers/static_session.hpp"
#include "interactions/dlsm.hpp"
#include "parallel/petsc_runtime.hpp"
#include "partition/parts.hpp"

namespace bdem {

void refuse_ucs3d_under_mpirun(const CaseConfig& c) {
  if (mpi_world_size() == 1) return;
  const std::string head = c.file + ": under mpirun a 3D UCS runs the cubic lattice's DLSM in its "
                                    "energy reading with solver.type = \"petsc\"; ";
  if (c.packing.type != "cubic")
    throw CaseError(head + "packing.type = \"" + c.packing.type +
                    "\" (a 3D packing file) runs on one process");
  if (c.bonds.dlsm_shear != "energy")
    throw CaseError(head + "bonds.dlsm_shear = \"" + c.bonds.dlsm_shear +
                    "\" (a non-symmetric K, UMFPACK's LU) runs on one process");
  if (c.solver.type != "petsc" && c.solver.type != "auto") // auto takes PETSc under mpirun
    throw CaseError(head + "solver.type = \"" + c.solver.type +
                    "\" runs on one process; under mpirun use --set solver.type=petsc");
}

StaticResult solve_ucs3d_by_parts(const CaseConfig& c, const Model& whole, const DofMap& dofs,
                                  LinearSolver& solver) {
  const int rank = mpi_world_rank(), ranks = mpi_world_size();
  std::vector<std::int32_t> mine;
  try {
    mine = lattice_slab(whole.particles, rank, ranks);
  } catch (const std::invalid_argument& e) {
    throw CaseError(c.file + ": " + e.what());
  }
  // The ghosts: every particle within 3 bonds of the slab (dlsm_halo_layers says why), so that
  // each owned row, assembled or applied, and each owned particle's net force are whole here.
  const Model part = cut_part_layers(whole, mine, dlsm_halo_layers, rank, ranks);
  const DofMap part_unknowns = part_dofs(dofs, part.part);
  StaticResult r = solve_case(c, part, part_unknowns, solver);
  // Every rank's owned displacements, by their ids in the whole model, to every rank.
  const int nc = whole.layout.components;
  std::vector<double> send;
  send.reserve(static_cast<std::size_t>(nc + 1) * part.part.owned);
  for (std::size_t p = 0; p < part.part.owned; ++p) {
    send.push_back(static_cast<double>(part.part.global_id[p]));
    for (int k = 0; k < nc; ++k)
      send.push_back(r.u[static_cast<std::size_t>(nc) * p + static_cast<std::size_t>(k)]);
  }
  const std::vector<double> all = mpi_allgatherv(send);
  std::vector<double> u(static_cast<std::size_t>(nc) * whole.particles.size(), 0.0);
  std::size_t got = 0;
  for (std::size_t at = 0; at < all.size(); at += static_cast<std::size_t>(nc) + 1, ++got) {
    const auto g = static_cast<std::size_t>(all[at]);
    for (int k = 0; k < nc; ++k)
      u[static_cast<std::size_t>(nc) * g + static_cast<std::size_t>(k)] =
          all[at + 1 + static_cast<std::size_t>(k)];
  }
  if (got != whole.particles.size())
    throw std::logic_error("solve_ucs3d_by_parts: the ranks' slabs do not cover the lattice once");
  r.u = std::move(u);
  return r;
}

} // namespace bdem
