// analyse() and factor(): PETSc's matrix from an assembled SymmetricMatrix that every rank holds
// whole (the mechanism diagnosis, the FEM reference, tests), each rank inserting its own rows.
// The blocks are the matrix's nodes; which component each unknown is, and the near-null space,
// come from the caller's UnknownLayout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "parallel/petsc_check.hpp"
#include "solvers/petsc_options.hpp"
#include "solvers/petsc_system.hpp"

namespace bdem {
namespace {

using Clock = std::chrono::steady_clock;

// The component of every unknown within its node's block of bs. With the caller's layout that is
// the layout's; without one a node's unknowns are its block's first components and bs is the
// most unknowns a node has.
std::vector<int> components(const SymmetricMatrix& A, const UnknownLayout& layout, int& bs) {
  std::vector<int> slot(A.n);
  const bool given = layout.block_size > 0 && static_cast<long>(layout.component.size()) == A.n;
  bs = 1;
  for (long p = 0; p < A.nodes(); ++p)
    bs = std::max(bs, static_cast<int>(A.node_ptr[p + 1] - A.node_ptr[p]));
  if (given) {
    if (layout.block_size < bs)
      throw std::invalid_argument("PetscSolver: a node has more unknowns than the layout's block");
    bs = layout.block_size;
  }
  for (long p = 0; p < A.nodes(); ++p) {
    int last = -1;
    for (long i = A.node_ptr[p]; i < A.node_ptr[p + 1]; ++i) {
      slot[i] = given ? layout.component[i] : static_cast<int>(i - A.node_ptr[p]);
      if (slot[i] <= last || slot[i] >= bs)
        throw std::invalid_argument("PetscSolver: the layout's components of a node are not "
                                    "increasing within its block");
      last = slot[i];
    }
  }
  return slot;
}

} // namespace

void PetscSolver::analyse(const SymmetricMatrix& A) {
  const UnprefixedOptions options;
  const auto t0 = Clock::now();
  System& S = *sys_;
  S.release();
  S.n = A.n;
  const std::vector<int> slot = components(A, layout_, S.bs);
  const long nodes = A.nodes();
  const PetscInt N = static_cast<PetscInt>(S.bs * nodes);
  S.split_rows(nodes);
  const long p0 = S.row0 / S.bs, p1 = S.row1 / S.bs;

  S.pad.assign(A.n, 0);
  S.extra.clear();
  std::vector<long> node_of(A.n);
  for (long p = 0; p < nodes; ++p) {
    std::vector<bool> used(S.bs, false);
    for (long i = A.node_ptr[p]; i < A.node_ptr[p + 1]; ++i) {
      S.pad[i] = static_cast<PetscInt>(S.bs * p + slot[i]);
      node_of[i] = p;
      used[slot[i]] = true;
    }
    for (int s = 0; s < S.bs; ++s)
      if (!used[s] && p >= p0 && p < p1) S.extra.push_back(static_cast<PetscInt>(S.bs * p + s));
  }

  // Block counts of this rank's rows from the node graph of the lower triangle.
  const long mine = p1 - p0;
  std::vector<PetscInt> full_d(mine, 0), full_o(mine, 0), upper_d(mine, 0), upper_o(mine, 0);
  const auto in_range = [&](long q) { return q >= p0 && q < p1; };
  const auto count = [&](long row, long column, bool upper) {
    if (!in_range(row)) return;
    (in_range(column) ? full_d : full_o)[row - p0]++;
    if (upper) (in_range(column) ? upper_d : upper_o)[row - p0]++;
  };
  std::vector<long> mark(nodes, -1);
  for (long p = 0; p < nodes; ++p) {
    mark[p] = p; // the diagonal block always exists (padding lives there)
    count(p, p, true);
    for (long col = A.node_ptr[p]; col < A.node_ptr[p + 1]; ++col)
      for (long k = A.colptr[col]; k < A.colptr[col + 1]; ++k) {
        const long q = node_of[A.rowind[k]]; // q > p: the lower triangle
        if (mark[q] == p) continue;
        mark[q] = p;
        count(p, q, true);
        count(q, p, false);
      }
  }
  S.create_matrix(N, full_d, full_o, upper_d, upper_o);

  // The caller's near-null space, or without one the block-constant vectors (what GAMG assumes
  // when it is given none), in this rank's rows.
  const bool given = layout_.block_size > 0 && static_cast<long>(layout_.component.size()) == A.n;
  const std::size_t count_modes = given ? layout_.near_null_space.size() : S.bs;
  std::vector<std::vector<double>> local(count_modes, std::vector<double>(S.row1 - S.row0, 0.0));
  for (std::size_t m = 0; m < count_modes; ++m) {
    if (given && static_cast<long>(layout_.near_null_space[m].size()) != A.n)
      throw std::invalid_argument("PetscSolver: a near-null-space vector of the wrong size");
    for (long i = 0; i < A.n; ++i)
      if (S.owns(S.pad[i]))
        local[m][S.pad[i] - S.row0] =
            given ? layout_.near_null_space[m][i] : (slot[i] == static_cast<int>(m) ? 1.0 : 0.0);
  }
  S.set_near_null_space(local);
  stats_.ordering = S.create_solver();
  stats_.analyse_seconds = seconds_since(t0);
  ++stats_.analyses;
  remember_pattern(A);
}

void PetscSolver::factor(const SymmetricMatrix& A, double shift) {
  const UnprefixedOptions options;
  const auto t0 = Clock::now();
  System& S = *sys_;
  if (!S.M || A.n != S.n || S.from_blocks)
    throw std::logic_error("PetscSolver::factor before analyse");
  petsc_check(MatZeroEntries(S.M), "MatZeroEntries");
  std::vector<PetscInt> rows;
  std::vector<PetscScalar> vals;
  double diag_sum = 0;
  // Every rank holds the whole K but inserts only the rows it owns: the lower triangle's entries
  // of a column in its rows, and the column as a row (the upper triangle) if it owns that row.
  std::vector<PetscInt> own_rows;
  std::vector<PetscScalar> own_vals;
  for (long col = 0; col < A.n; ++col) {
    const long k0 = A.colptr[col], k1 = A.colptr[col + 1];
    rows.clear(), vals.clear(), own_rows.clear(), own_vals.clear();
    for (long k = k0; k < k1; ++k) {
      const PetscInt row = S.pad[A.rowind[k]];
      const bool diag = A.rowind[k] == col;
      const double v = A.values[k] + (diag ? shift : 0.0);
      if (diag) diag_sum += std::abs(A.values[k]);
      if (S.owns(row)) own_rows.push_back(row), own_vals.push_back(v);
      if (!diag) rows.push_back(row), vals.push_back(v);
    }
    const PetscInt c = S.pad[col];
    if (!own_rows.empty())
      petsc_check(MatSetValues(S.M, static_cast<PetscInt>(own_rows.size()), own_rows.data(), 1, &c,
                               own_vals.data(), ADD_VALUES),
                  "MatSetValues");
    // The upper triangle: the same column as a row, less the diagonal.
    if (!rows.empty() && S.owns(c))
      petsc_check(MatSetValues(S.M, 1, &c, static_cast<PetscInt>(rows.size()), rows.data(),
                               vals.data(), ADD_VALUES),
                  "MatSetValues");
  }
  S.padding_diagonal = A.n ? diag_sum / static_cast<double>(A.n) : 1.0;
  if (S.padding_diagonal == 0) S.padding_diagonal = 1;
  S.set_up(shift);
  stats_.factor_seconds = seconds_since(t0);
  note_multigrid();
}

} // namespace bdem
