#include "solvers/CholmodSolver.hpp"

#include "linalg/blas_threads.hpp"
#include "solvers/nested_dissection.hpp"

#include <cholmod.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <omp.h>
#include <sstream>

namespace bdem {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A view of our lower-triangle CSC as a CHOLMOD matrix: no copy.
cholmod_sparse view(const SymmetricMatrix& A) {
  cholmod_sparse s{};
  s.nrow = s.ncol = static_cast<size_t>(A.n);
  s.nzmax = static_cast<size_t>(A.nnz());
  s.p = const_cast<long*>(A.colptr.data());
  s.i = const_cast<long*>(A.rowind.data());
  s.x = const_cast<double*>(A.values.data());
  s.stype = -1; // lower triangle holds the matrix
  s.itype = CHOLMOD_LONG;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

// CHOLMOD's own OpenMP loops ask for a compiled-in thread count (4), whatever the machine has; on
// two cores they oversubscribe and spin against the BLAS threads, tripling the time of analysis
// and factorisation here. They are serialised while CHOLMOD runs; the BLAS keeps its threads.
class SerialOpenMP {
public:
  SerialOpenMP() : saved_(omp_get_max_active_levels()) { omp_set_max_active_levels(0); }
  ~SerialOpenMP() { omp_set_max_active_levels(saved_); }
  SerialOpenMP(const SerialOpenMP&) = delete;
  SerialOpenMP& operator=(const SerialOpenMP&) = delete;

private:
  int saved_;
};

} // namespace

struct CholmodSolver::Impl {
  cholmod_common c{};
  cholmod_factor* L = nullptr;
  long n = -1, nnz = -1;
  std::vector<double> diagonal; // of the factored matrix, kept through modify()
  Impl() {
    cholmod_l_start(&c);
    c.print = 0; // we report problems ourselves
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.final_ll = 1;
    // Supernode amalgamation: merge a child into its parent when the merged supernode stays small
    // (nrelax columns) or the explicit zeros it adds stay few (zrelax). Bigger supernodes than
    // CHOLMOD's defaults (4/16/48, 0.8/0.1/0.05) give the BLAS longer dense blocks; measured on
    // the 1e6-particle lattice: factor 16 s against 20 s (means of repeated runs), 8% more memory.
    c.nrelax[0] = 8;
    c.nrelax[1] = 32;
    c.nrelax[2] = 128;
    c.zrelax[0] = 0.8;
    c.zrelax[1] = 0.2;
    c.zrelax[2] = 0.08;
  }
  ~Impl() {
    if (L) cholmod_l_free_factor(&L, &c);
    cholmod_l_finish(&c);
  }
  void check(const char* what) const {
    if (c.status == CHOLMOD_OUT_OF_MEMORY)
      throw std::runtime_error(std::string(what) + ": CHOLMOD ran out of memory");
    if (c.status < 0)
      throw std::runtime_error(std::string(what) + ": CHOLMOD error " + std::to_string(c.status));
  }
};

CholmodSolver::CholmodSolver(std::string ordering)
    : impl_(std::make_unique<Impl>()), ordering_(std::move(ordering)) {
  if (ordering_ != "geometric" && ordering_ != "nested_dissection" && ordering_ != "amd" &&
      ordering_ != "cholmod")
    throw std::invalid_argument("unknown CHOLMOD ordering '" + ordering_ +
                                "' (expected geometric, nested_dissection, amd or cholmod)");
}

CholmodSolver::~CholmodSolver() = default;

void CholmodSolver::analyse(const SymmetricMatrix& A) {
  const SerialOpenMP serial;
  const auto t0 = Clock::now();
  auto& c = impl_->c;
  if (impl_->L) cholmod_l_free_factor(&impl_->L, &c);
  cholmod_sparse As = view(A);
  stats_.ordering = ordering_;
  if (ordering_ == "cholmod") {
    c.nmethods = 0; // CHOLMOD's default strategy on the full matrix
    impl_->L = cholmod_l_analyze(&As, &c);
  } else {
    // Order the node graph (one node per particle), then expand to the node's unknowns.
    const long nodes = A.nodes();
    std::vector<long> node_of(A.n);
    for (long p = 0; p < nodes; ++p)
      for (long k = A.node_ptr[p]; k < A.node_ptr[p + 1]; ++k)
        node_of[k] = p;
    std::vector<long> gp(nodes + 1, 0), gi;
    gi.reserve(A.nnz() / 3 + nodes);
    for (long p = 0; p < nodes; ++p) {
      if (A.node_ptr[p] < A.node_ptr[p + 1]) {
        const long col = A.node_ptr[p]; // a node's first column lists all its lower neighbours
        long last = -1;
        for (long k = A.colptr[col]; k < A.colptr[col + 1]; ++k) {
          const long q = node_of[A.rowind[k]];
          if (q != last) gi.push_back(q), last = q;
        }
      }
      gp[p + 1] = static_cast<long>(gi.size());
    }
    cholmod_sparse G{};
    G.nrow = G.ncol = static_cast<size_t>(nodes);
    G.nzmax = gi.size();
    G.p = gp.data();
    G.i = gi.data();
    G.stype = -1;
    G.itype = CHOLMOD_LONG;
    G.xtype = CHOLMOD_PATTERN;
    G.dtype = CHOLMOD_DOUBLE;
    G.sorted = 1;
    G.packed = 1;
    std::vector<long> node_perm(nodes);
    if (ordering_ == "geometric") {
      if (static_cast<long>(A.node_xy.size()) != 2 * nodes)
        throw std::invalid_argument("geometric ordering needs the particles' positions");
      // Symmetric adjacency from the lower triangle's node graph.
      std::vector<long> ap(nodes + 1, 0);
      for (long p = 0; p < nodes; ++p)
        for (long k = gp[p]; k < gp[p + 1]; ++k)
          if (gi[k] != p) ++ap[p + 1], ++ap[gi[k] + 1];
      for (long p = 0; p < nodes; ++p)
        ap[p + 1] += ap[p];
      std::vector<long> adj(ap[nodes]), fill(ap.begin(), ap.end() - 1);
      for (long p = 0; p < nodes; ++p)
        for (long k = gp[p]; k < gp[p + 1]; ++k)
          if (gi[k] != p) adj[fill[p]++] = gi[k], adj[fill[gi[k]]++] = p;
      node_perm = geometric_nested_dissection(ap, adj, A.node_xy);
    } else if (ordering_ == "nested_dissection") {
      cholmod_l_metis(&G, nullptr, 0, /*postorder=*/1, node_perm.data(), &c);
    } else {
      cholmod_l_amd(&G, nullptr, 0, node_perm.data(), &c);
    }
    impl_->check("ordering the particle graph");
    std::vector<long> perm;
    perm.reserve(A.n);
    for (long p : node_perm)
      for (long k = A.node_ptr[p]; k < A.node_ptr[p + 1]; ++k)
        perm.push_back(k);
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
    c.postorder = 1;
    impl_->L = cholmod_l_analyze_p(&As, perm.data(), nullptr, 0, &c);
  }
  impl_->check("symbolic analysis");
  impl_->n = A.n;
  impl_->nnz = A.nnz();
  stats_.factor_flops = c.fl;
  stats_.factor_nnz = c.lnz;
  remember_pattern(A);
  stats_.analyse_seconds = since(t0);
  ++stats_.analyses;
}

void CholmodSolver::factor(const SymmetricMatrix& A, double shift) {
  if (!impl_->L || !analysed_for(A)) analyse(A);
  const SerialOpenMP serial;
  const BlasThreads blas(stats_.factor_flops);
  const auto t0 = Clock::now();
  auto& c = impl_->c;
  cholmod_sparse As = view(A);
  double beta[2] = {shift, 0.0};
  cholmod_l_factorize_p(&As, beta, nullptr, 0, impl_->L, &c);
  stats_.factor_seconds = since(t0);
  impl_->diagonal = A.diagonal();
  for (double& d : impl_->diagonal)
    d += shift;
  if (c.status == CHOLMOD_NOT_POSDEF) {
    const long at = static_cast<long>(impl_->L->minor);
    throw SingularSystem("stiffness matrix is not positive definite (CHOLMOD stopped at unknown " +
                             std::to_string(at) + ")",
                         at);
  }
  impl_->check("numeric factorisation");
}

bool CholmodSolver::suspect_singular() const {
  // Well-posed lattices give 1e-3..1e-1 here (rotations and translations differ in scale); a
  // mechanism that survives the factorisation leaves a round-off pivot and ~1e-17.
  return !(rcond() > 1e-10);
}

double CholmodSolver::rcond() const {
  return impl_->L ? cholmod_l_rcond(impl_->L, &impl_->c) : 0.0;
}

std::vector<double> CholmodSolver::solve(const std::vector<double>& b) {
  if (!impl_->L || static_cast<long>(b.size()) != impl_->n)
    throw std::logic_error("CholmodSolver::solve: factor a matrix of matching size first");
  const SerialOpenMP serial;
  const BlasThreads blas(stats_.factor_flops);
  const auto t0 = Clock::now();
  auto& c = impl_->c;
  cholmod_dense B{};
  B.nrow = B.d = B.nzmax = b.size();
  B.ncol = 1;
  B.x = const_cast<double*>(b.data());
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* X = cholmod_l_solve(CHOLMOD_A, impl_->L, &B, &c);
  impl_->check("solve");
  const double* xp = static_cast<const double*>(X->x);
  std::vector<double> x(xp, xp + b.size());
  cholmod_l_free_dense(&X, &c);
  stats_.solve_seconds = since(t0);
  return x;
}

void LowRankColumns::add(const std::vector<long>& rows, const std::vector<double>& vals) {
  rowind.insert(rowind.end(), rows.begin(), rows.end());
  values.insert(values.end(), vals.begin(), vals.end());
  colptr.push_back(static_cast<long>(rowind.size()));
}

bool CholmodSolver::modify(bool update, const LowRankColumns& C, double pivot_tolerance) {
  auto& L = impl_->L;
  if (!L || L->xtype == CHOLMOD_PATTERN)
    throw std::logic_error("CholmodSolver::modify: factor a matrix first");
  if (C.columns() == 0) return true;
  const SerialOpenMP serial;
  const long n = impl_->n;
  auto& c = impl_->c;
  // Rows of P C: the row of unknown r is its position in the ordering, where Perm[k] = r.
  const long* perm = static_cast<const long*>(L->Perm);
  std::vector<long> position(n);
  for (long k = 0; k < n; ++k)
    position[perm[k]] = k;
  const double sign = update ? 1.0 : -1.0;
  std::vector<long> rows;
  std::vector<std::pair<long, double>> column;
  std::vector<double> x;
  rows.reserve(C.rowind.size());
  x.reserve(C.values.size());
  for (long j = 0; j < C.columns(); ++j) {
    column.clear();
    for (long k = C.colptr[j]; k < C.colptr[j + 1]; ++k) {
      const long r = C.rowind[k];
      if (r < 0 || r >= n) throw std::out_of_range("CholmodSolver::modify: row out of range");
      column.emplace_back(position[r], C.values[k]);
      impl_->diagonal[r] += sign * C.values[k] * C.values[k];
    }
    std::sort(column.begin(), column.end()); // updown takes sorted columns
    for (const auto& [row, v] : column)
      rows.push_back(row), x.push_back(v);
  }
  std::vector<long> colptr(C.colptr);
  cholmod_sparse Cs{};
  Cs.nrow = static_cast<size_t>(n);
  Cs.ncol = static_cast<size_t>(C.columns());
  Cs.nzmax = std::max<size_t>(1, rows.size());
  Cs.p = colptr.data();
  Cs.i = rows.data();
  Cs.x = x.data();
  Cs.stype = 0;
  Cs.itype = CHOLMOD_LONG;
  Cs.xtype = CHOLMOD_REAL;
  Cs.dtype = CHOLMOD_DOUBLE;
  Cs.sorted = 1;
  Cs.packed = 1;
  const auto t0 = Clock::now();
  cholmod_l_updown(update ? 1 : 0, &Cs, L, &c);
  stats_.factor_seconds = since(t0);
  impl_->check(update ? "factor update" : "factor downdate");
  if (c.status == CHOLMOD_NOT_POSDEF) return false;
  // A simplicial LDL' factor now: column k starts with its pivot d_k, which a downdate to a
  // singular matrix leaves at round-off (or below zero) against the matrix's diagonal entry.
  const long* Lp = static_cast<const long*>(L->p);
  const double* Lx = static_cast<const double*>(L->x);
  for (long k = 0; k < n; ++k)
    if (!(Lx[Lp[k]] > pivot_tolerance * impl_->diagonal[perm[k]])) return false;
  return true;
}

} // namespace bdem
