// factor_blocks(): PETSc's matrix straight from the caller's block rows. Each rank computes and
// inserts only its own block rows, in chunks (computed in parallel, inserted in order), so no
// copy of the whole matrix is ever held; the structure is kept while the caller's key is.
#include <petscao.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "parallel/petsc_check.hpp"
#include "solvers/petsc_mechanism_probe.hpp"
#include "solvers/petsc_options.hpp"
#include "solvers/petsc_system.hpp"

namespace bdem {
namespace {

using Clock = std::chrono::steady_clock;

// The numbering of the blocks. A whole problem (held by every rank): the caller's order, cut
// into one contiguous run per rank. A rank's part: its owned blocks, in their order, follow the
// lower ranks' ones, and the ghosts' blocks are asked of their owners through a PETSc
// application ordering.
void number_blocks(PetscSolver::System& S, const BlockDistribution& d, long blocks) {
  S.pos.assign(blocks, 0);
  S.mine.clear();
  S.part = d.distributed;
  if (!S.part) {
    if (static_cast<long>(d.order.size()) != blocks)
      throw std::invalid_argument("PetscSolver: the block order does not list every block");
    S.global_blocks = static_cast<PetscInt>(blocks);
    S.split_rows(blocks);
    for (long t = 0; t < blocks; ++t)
      S.pos[d.order[t]] = static_cast<PetscInt>(t);
    S.mine.assign(d.order.begin() + S.row0 / S.bs, d.order.begin() + S.row1 / S.bs);
    S.block_id.assign(S.mine.begin(), S.mine.end());
    return;
  }
  if (static_cast<long>(d.global_id.size()) != blocks || static_cast<long>(d.owned) > blocks)
    throw std::invalid_argument("PetscSolver: the distribution does not name every block");
  const auto owned = static_cast<PetscInt>(d.owned);
  PetscInt first = 0, total = 0;
  petsc_check(MPI_Exscan(&owned, &first, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD), "MPI_Exscan");
  petsc_check(MPI_Allreduce(&owned, &total, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD),
              "MPI_Allreduce");
  PetscMPIInt rank = 0;
  petsc_check(MPI_Comm_rank(PETSC_COMM_WORLD, &rank), "MPI_Comm_rank");
  if (rank == 0) first = 0; // MPI_Exscan leaves rank 0's result undefined
  S.global_blocks = total;
  S.row0 = S.bs * first, S.row1 = S.bs * (first + owned);
  std::vector<PetscInt> app(owned), petsc(owned);
  for (PetscInt k = 0; k < owned; ++k) {
    S.mine.push_back(static_cast<std::int32_t>(k));
    S.pos[k] = first + k;
    app[k] = static_cast<PetscInt>(d.global_id[k]);
    petsc[k] = first + k;
  }
  S.block_id.assign(d.global_id.begin(), d.global_id.begin() + owned);
  S.ghost_blocks.assign(d.global_id.begin() + owned, d.global_id.end());
  AO ao = nullptr;
  petsc_check(AOCreateMemoryScalable(PETSC_COMM_WORLD, owned, app.data(), petsc.data(), &ao),
              "AOCreateMemoryScalable");
  petsc_check(
      AOApplicationToPetsc(ao, static_cast<PetscInt>(S.ghost_blocks.size()), S.ghost_blocks.data()),
      "AOApplicationToPetsc");
  petsc_check(AODestroy(&ao), "AODestroy");
  for (std::size_t g = 0; g < S.ghost_blocks.size(); ++g)
    S.pos[owned + g] = S.ghost_blocks[g];
}

// M as a sequential AIJ matrix on S.csr_* (one process, the whole problem): every block row's
// point rows in block order, each row's blocks in column order; the values zero, filled in place
// by fill_values. The structure is written on the threads, nothing is inserted.
void create_csr_matrix(PetscSolver::System& S, const BlockRowSource& rows) {
  const long nb = static_cast<long>(S.mine.size());
  const int bs = S.bs;
  S.csr_block_start.assign(nb + 1, 0);
  for (long t = 0; t < nb; ++t)
    S.csr_block_start[t + 1] = S.csr_block_start[t] + bs * bs * (1 + rows.degree(S.mine[t]));
  const long nnz = S.csr_block_start[nb];
  S.csr_i.assign(bs * nb + 1, 0);
  S.csr_j.resize(nnz); // uninitialised: first touched by the threads below (and fill_values)
  S.csr_a.resize(nnz);
  S.csr_order.assign(nnz / (bs * bs), 0);
#pragma omp parallel
  {
    std::vector<std::pair<PetscInt, int>> blocks;
#pragma omp for schedule(static)
    for (long t = 0; t < nb; ++t) {
      const std::int32_t p = S.mine[t];
      const int deg = rows.degree(p), width = bs * (1 + deg);
      blocks.resize(1 + deg);
      blocks[0] = {static_cast<PetscInt>(t), 0};
      for (int k = 0; k < deg; ++k)
        blocks[1 + k] = {S.pos[rows.neighbours(p)[k]], 1 + k};
      std::sort(blocks.begin(), blocks.end());
      const long start = S.csr_block_start[t], first = start / (bs * bs);
      for (int k = 0; k <= deg; ++k)
        S.csr_order[first + blocks[k].second] = static_cast<std::uint8_t>(k);
      for (int r = 0; r < bs; ++r) {
        S.csr_i[bs * t + r] = static_cast<PetscInt>(start + r * width);
        for (int k = 0; k <= deg; ++k)
          for (int c = 0; c < bs; ++c)
            S.csr_j[start + r * width + k * bs + c] = bs * blocks[k].first + c;
      }
    }
  }
  S.csr_i[bs * nb] = static_cast<PetscInt>(nnz);
  const PetscInt N = bs * static_cast<PetscInt>(nb);
  petsc_check(MatCreateSeqAIJWithArrays(PETSC_COMM_SELF, N, N, S.csr_i.data(), S.csr_j.data(),
                                        S.csr_a.data(), &S.M),
              "MatCreateSeqAIJWithArrays");
  petsc_check(MatSetOptionsPrefix(S.M, kSolverPrefix), "MatSetOptionsPrefix");
  petsc_check(MatSetBlockSize(S.M, bs), "MatSetBlockSize");
  petsc_check(MatSetFromOptions(S.M), "MatSetFromOptions");
  petsc_check(MatSetOption(S.M, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE), "MatSetOption");
  petsc_check(MatSetOption(S.M, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption");
  petsc_check(MatSetOption(S.M, MAT_SYMMETRY_ETERNAL, PETSC_TRUE), "MatSetOption");
  S.own_csr = true;
}

// Whether the next structure may be M on arrays of its own: asked for (factor_operator), one
// process and the whole problem, blocks of at most 254 neighbours (csr_order's bytes), and no
// -bdem_mat_type (which the insertion path honours) and -bdem_stand_in_csr not 0.
bool csr_possible(const PetscSolver::System& S, const BlockSystem& system) {
  if (!S.want_csr || system.distribution.distributed) return false;
  PetscMPIInt size = 1;
  petsc_check(MPI_Comm_size(PETSC_COMM_WORLD, &size), "MPI_Comm_size");
  PetscBool type_given = PETSC_FALSE;
  petsc_check(PetscOptionsHasName(nullptr, kSolverPrefix, "-mat_type", &type_given), "options");
  if (size > 1 || type_given || !solver_switch("stand_in_csr", true)) return false;
  const BlockRowSource& rows = *system.rows;
  for (std::size_t p = 0; p < rows.blocks(); ++p)
    if (rows.degree(p) > 254) return false;
  return true;
}

} // namespace

void PetscSolver::build_structure(const BlockSystem& system) {
  System& S = *sys_;
  const BlockRowSource& rows = *system.rows;
  const long blocks = static_cast<long>(rows.blocks());
  const bool csr = csr_possible(S, system);
  S.want_csr = false;
  S.release();
  S.bs = rows.block_size();
  number_blocks(S, system.distribution, blocks);
  // Unknowns to PETSc rows (a component that is no unknown is a padding row), and for a part
  // where solve() finds each value: this rank's x, or after it the ghosts'.
  const long t0r = S.row0 / S.bs, mine = static_cast<long>(S.mine.size());
  S.pad.clear();
  S.extra.clear();
  S.source.clear();
  S.pad.reserve(static_cast<std::size_t>(S.bs) * blocks);
  if (S.part) S.source.reserve(static_cast<std::size_t>(S.bs) * blocks);
  for (long p = 0; p < blocks; ++p)
    for (int c = 0; c < S.bs; ++c) {
      const PetscInt row = static_cast<PetscInt>(S.bs * S.pos[p] + c);
      if (rows.unknown(p, c)) {
        if (S.part)
          S.source.push_back(static_cast<PetscInt>(
              p < mine ? row - S.row0 : (S.row1 - S.row0) + S.bs * (p - mine) + c));
        S.pad.push_back(row);
      } else if (S.owns(row)) {
        S.extra.push_back(row);
      }
    }
  S.n = static_cast<long>(S.pad.size());
  std::vector<PetscInt> full_d(mine, 1), full_o(mine, 0), upper_d(mine, 1), upper_o(mine, 0);
  for (long k = 0; k < mine; ++k) {
    const std::int32_t p = S.mine[k];
    const std::int32_t* q = rows.neighbours(p);
    for (int e = 0; e < rows.degree(p); ++e) {
      const long tq = S.pos[q[e]];
      const bool here = tq >= t0r && tq < t0r + mine;
      (here ? full_d : full_o)[k]++;
      if (tq > t0r + k) (here ? upper_d : upper_o)[k]++;
    }
  }
  if (csr)
    create_csr_matrix(S, rows);
  else
    S.create_matrix(S.bs * S.global_blocks, full_d, full_o, upper_d, upper_o);
  // This rank's rows of the near-null space (the padding rows stay zero).
  std::vector<std::vector<double>> local(system.near_null_space.size(),
                                         std::vector<double>(S.row1 - S.row0, 0.0));
  for (std::size_t m = 0; m < local.size(); ++m) {
    if (static_cast<long>(system.near_null_space[m].size()) != S.n)
      throw std::invalid_argument("PetscSolver: a near-null-space vector of the wrong size");
    for (long i = 0; i < S.n; ++i)
      if (S.owns(S.pad[i])) local[m][S.pad[i] - S.row0] = system.near_null_space[m][i];
  }
  S.set_near_null_space(local);
  stats_.ordering = S.create_solver();
  S.from_blocks = true;
  S.structure_key = system.structure_key;
  ++stats_.analyses;
}

void PetscSolver::fill_values(const BlockRowSource& rows) {
  System& S = *sys_;
  const int bs = S.bs;
  const long mine = static_cast<long>(S.mine.size());
  constexpr long chunk = 32768;
  std::vector<long> off(chunk + 1);
  std::vector<double> buf;
  std::vector<PetscInt> cols;
  std::vector<std::pair<PetscInt, int>> blocks;
  std::vector<double> sorted;
  double diag_sum = 0, diag_count = 0;
  std::vector<long> unheld; // blocks with an unknown that nothing holds
  if (S.own_csr) {          // the values in place, on the threads; then the diagonal in order
#pragma omp parallel
    {
      std::vector<double> row;
#pragma omp for schedule(static)
      for (long t = 0; t < mine; ++t) {
        const std::int32_t p = S.mine[t];
        const int deg = rows.degree(p), width = bs * (1 + deg);
        row.resize(static_cast<std::size_t>(bs * width));
        rows.row(p, row.data());
        const long start = S.csr_block_start[t], first = start / (bs * bs);
        for (int r = 0; r < bs; ++r)
          for (int k = 0; k <= deg; ++k)
            std::copy_n(&row[r * width + k * bs], bs,
                        &S.csr_a[start + r * width + S.csr_order[first + k] * bs]);
      }
    }
    for (long t = 0; t < mine; ++t) {
      const std::int32_t p = S.mine[t];
      const int width = bs * (1 + rows.degree(p));
      const long start = S.csr_block_start[t], first = start / (bs * bs);
      for (int c = 0; c < bs; ++c) {
        if (!rows.unknown(p, c)) continue;
        const double d = S.csr_a[start + c * width + S.csr_order[first] * bs + c];
        diag_sum += std::abs(d), ++diag_count;
        if (!(d > 0) && (unheld.empty() || unheld.back() != S.block_id[t]))
          unheld.push_back(S.block_id[t]);
      }
    }
  }
  for (long c0 = 0; c0 < mine && !S.own_csr; c0 += chunk) {
    const long c1 = std::min(mine, c0 + chunk);
    off[0] = 0;
    for (long t = c0; t < c1; ++t)
      off[t - c0 + 1] = off[t - c0] + bs * bs * (1 + rows.degree(S.mine[t]));
    buf.resize(off[c1 - c0]);
#pragma omp parallel for schedule(static)
    for (long t = c0; t < c1; ++t)
      rows.row(S.mine[t], buf.data() + off[t - c0]);
    for (long t = c0; t < c1; ++t) {
      const std::int32_t p = S.mine[t];
      const int deg = rows.degree(p), width = bs * (1 + deg);
      const double* v = buf.data() + off[t - c0];
      for (int c = 0; c < bs; ++c) {
        if (!rows.unknown(p, c)) continue;
        const double d = v[c * width + c];
        diag_sum += std::abs(d), ++diag_count;
        // Nothing holds this unknown: a mechanism by itself.
        if (!(d > 0) && (unheld.empty() || unheld.back() != S.block_id[t]))
          unheld.push_back(S.block_id[t]);
      }
      // PETSc inserts a row fastest with its columns in increasing order.
      blocks.resize(1 + deg);
      const PetscInt row = S.row0 / bs + static_cast<PetscInt>(t);
      blocks[0] = {row, 0};
      for (int k = 0; k < deg; ++k)
        blocks[1 + k] = {S.pos[rows.neighbours(p)[k]], 1 + k};
      std::sort(blocks.begin(), blocks.end());
      cols.resize(1 + deg);
      sorted.resize(bs * width);
      for (int k = 0; k <= deg; ++k) {
        cols[k] = blocks[k].first;
        for (int r = 0; r < bs; ++r)
          std::copy_n(v + r * width + blocks[k].second * bs, bs, &sorted[r * width + k * bs]);
      }
      petsc_check(
          MatSetValuesBlocked(S.M, 1, &row, 1 + deg, cols.data(), sorted.data(), ADD_VALUES),
          "MatSetValuesBlocked");
    }
  }
  double sums[3] = {diag_sum, diag_count, static_cast<double>(unheld.size())};
  petsc_check(MPI_Allreduce(MPI_IN_PLACE, sums, 3, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD),
              "MPI_Allreduce");
  // Found while filling (every rank takes the branch): the probe's scaling needs a diagonal.
  if (sums[2] > 0) {
    std::vector<long> ids = gather_ids(unheld);
    throw SingularSystem(count_of(ids.size(), "block") + " with unknowns of no stiffness at all",
                         -1, std::move(ids));
  }
  S.padding_diagonal = sums[1] > 0 && sums[0] > 0 ? sums[0] / sums[1] : 1.0;
}

bool PetscSolver::factor_blocks(BlockSystem system) {
  if (!system.rows) throw std::invalid_argument("PetscSolver::factor_blocks: no block rows");
  const UnprefixedOptions options;
  auto t0 = Clock::now();
  System& S = *sys_;
  int same = S.M && !S.A && S.from_blocks && S.structure_key == system.structure_key;
  // Every rank must take the same branch (the structure is built collectively).
  petsc_check(MPI_Allreduce(MPI_IN_PLACE, &same, 1, MPI_INT, MPI_MIN, PETSC_COMM_WORLD),
              "MPI_Allreduce");
  const bool reuse = same != 0;
  if (!reuse)
    build_structure(system);
  else
    petsc_check(MatZeroEntries(S.M), "MatZeroEntries");
  system.distribution = {};
  system.near_null_space.clear();
  stats_.analyse_seconds = seconds_since(t0);

  t0 = Clock::now();
  fill_values(*system.rows);
  // The rows' adjacency and buffers go before the preconditioner's set-up, where memory peaks.
  system.rows.reset();
  stats_.assemble_seconds = seconds_since(t0);
  t0 = Clock::now();
  S.set_up(0.0);
  stats_.factor_seconds = seconds_since(t0);
  note_multigrid();
  t0 = Clock::now();
  check_for_mechanism();
  stats_.probe_seconds = seconds_since(t0);
  return reuse;
}

} // namespace bdem
