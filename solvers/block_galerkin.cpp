#include "solvers/block_galerkin.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "linalg/NoInitVector.hpp"
#include "parallel/petsc_check.hpp"

namespace bdem {
namespace {

// Sorted lists of aggregates, one per block (CSR-like): block k's at id[ptr[k] .. ptr[k + 1]).
struct Lists {
  std::vector<PetscInt> ptr, id;
  PetscInt size(PetscInt k) const { return ptr[k + 1] - ptr[k]; }
  const PetscInt* of(PetscInt k) const { return id.data() + ptr[k]; }
};

// Block k's list is the set of aggregates collect(k, add) adds: counted on the threads, then
// collected again and written in place, sorted.
template <class Collect>
Lists make_lists(PetscInt blocks, PetscInt count, const Collect& collect) {
  Lists L;
  L.ptr.assign(blocks + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
#pragma omp parallel
    {
      std::vector<char> seen(count, 0);
      std::vector<PetscInt> got;
#pragma omp for schedule(dynamic, 1024)
      for (PetscInt k = 0; k < blocks; ++k) {
        got.clear();
        collect(k, [&](PetscInt a) {
          if (!seen[a]) seen[a] = 1, got.push_back(a);
        });
        for (PetscInt a : got)
          seen[a] = 0;
        if (pass == 0) {
          L.ptr[k + 1] = static_cast<PetscInt>(got.size());
        } else {
          std::sort(got.begin(), got.end());
          std::copy(got.begin(), got.end(), L.id.begin() + L.ptr[k]);
        }
      }
    }
    if (pass == 0) {
      for (PetscInt k = 0; k < blocks; ++k)
        L.ptr[k + 1] += L.ptr[k];
      L.id.resize(L.ptr[blocks]);
    }
  }
  return L;
}

Mat csr_matrix(MPI_Comm comm, PetscInt rows, PetscInt columns, int row_bs, int column_bs,
               const std::vector<PetscInt>& ia, const std::vector<PetscInt>& ja,
               const std::vector<PetscScalar>& va) {
  Mat M = nullptr;
  petsc_check(MatCreate(comm, &M), "MatCreate");
  petsc_check(MatSetSizes(M, rows, columns, rows, columns), "MatSetSizes");
  petsc_check(MatSetBlockSizes(M, row_bs, column_bs), "MatSetBlockSizes");
  petsc_check(MatSetType(M, MATSEQAIJ), "MatSetType");
  petsc_check(MatSeqAIJSetPreallocationCSR(M, ia.data(), ja.data(), va.data()),
              "MatSeqAIJSetPreallocationCSR");
  return M;
}

// The arrays of a matrix made on them (MatCreateSeqAIJWithArrays), alive as long as it is.
struct Csr {
  std::vector<PetscInt> ia, ja;
  NoInitVector<PetscScalar> va;
};
PetscErrorCode destroy_csr(void* p) {
  delete static_cast<Csr*>(p);
  return 0;
}

// A matrix on the arrays themselves, no copy: the prolongator is the set-up's largest product.
Mat csr_matrix_in_place(MPI_Comm comm, PetscInt rows, PetscInt columns, int row_bs, int column_bs,
                        Csr&& arrays) {
  Csr* held = new Csr(std::move(arrays));
  Mat M = nullptr;
  PetscContainer c = nullptr;
  try {
    petsc_check(MatCreateSeqAIJWithArrays(comm, rows, columns, held->ia.data(), held->ja.data(),
                                          held->va.data(), &M),
                "MatCreateSeqAIJWithArrays");
    petsc_check(PetscContainerCreate(comm, &c), "PetscContainerCreate");
  } catch (...) {
    if (M) MatDestroy(&M);
    delete held;
    throw;
  }
  petsc_check(PetscContainerSetPointer(c, held), "PetscContainerSetPointer");
  petsc_check(PetscContainerSetUserDestroy(c, destroy_csr), "PetscContainerSetUserDestroy");
  petsc_check(PetscObjectCompose(reinterpret_cast<PetscObject>(M), "bdem_csr_arrays",
                                 reinterpret_cast<PetscObject>(c)),
              "PetscObjectCompose");
  petsc_check(PetscContainerDestroy(&c), "PetscContainerDestroy"); // M holds it now
  petsc_check(MatSetBlockSizes(M, row_bs, column_bs), "MatSetBlockSizes");
  return M;
}

} // namespace

SmoothedGalerkin smoothed_galerkin(Mat A, int bs, int nm, const std::vector<PetscInt>& agg,
                                   PetscInt count, const std::vector<PetscScalar>& q,
                                   const PetscScalar* dinv, double omega) {
  const MPI_Comm comm = PetscObjectComm(reinterpret_cast<PetscObject>(A));
  const PetscInt blocks = static_cast<PetscInt>(agg.size());
  const PetscInt rows = bs * blocks;
  PetscInt n = 0;
  const PetscInt *ia = nullptr, *ja = nullptr;
  PetscBool done = PETSC_FALSE;
  petsc_check(MatGetRowIJ(A, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done), "MatGetRowIJ");
  if (!done || n != rows || q.size() != static_cast<std::size_t>(rows) * nm)
    throw std::logic_error("smoothed_galerkin: a matrix of " + std::to_string(n) + " rows for " +
                           std::to_string(blocks) + " blocks of " + std::to_string(bs));
  const PetscScalar* va = nullptr;
  petsc_check(MatSeqAIJGetArrayRead(A, &va), "MatSeqAIJGetArrayRead");

  // N_k: block k's neighbour blocks (and itself), the column blocks of A's row k.
  const Lists N = make_lists(blocks, blocks, [&](PetscInt k, const auto& add) {
    add(k);
    for (PetscInt e = ia[bs * k]; e < ia[bs * (k + 1)]; ++e)
      add(ja[e] / bs);
  });
  // S_k: the aggregates of N_k, the column blocks of P's row k.
  const Lists S = make_lists(blocks, count, [&](PetscInt k, const auto& add) {
    for (PetscInt i = 0; i < N.size(k); ++i)
      add(agg[N.of(k)[i]]);
  });
  // P, row r = bs k + c: S_k's aggregates, nm columns each, from p_start[r].
  std::vector<PetscInt> p_start(rows + 1, 0);
  for (PetscInt k = 0; k < blocks; ++k)
    for (int c = 0; c < bs; ++c)
      p_start[bs * k + c + 1] = p_start[bs * k + c] + nm * S.size(k);
  NoInitVector<PetscScalar> pv(p_start[rows]); // written whole on the threads below
#pragma omp parallel
  {
    std::vector<PetscInt> slot(count, -1);
#pragma omp for schedule(dynamic, 1024)
    for (PetscInt k = 0; k < blocks; ++k) {
      const PetscInt ns = S.size(k);
      for (PetscInt s = 0; s < ns; ++s)
        slot[S.of(k)[s]] = s;
      for (int c = 0; c < bs; ++c) {
        const PetscInt r = bs * k + c;
        PetscScalar* pr = &pv[p_start[r]];
        std::fill(pr, pr + ns * nm, 0.0);
        for (PetscInt e = ia[r]; e < ia[r + 1]; ++e) { // (A P0) on row r
          const PetscInt col = ja[e];
          PetscScalar* to = pr + nm * slot[agg[col / bs]];
          const PetscScalar* from = &q[static_cast<std::size_t>(col) * nm];
          for (int m = 0; m < nm; ++m)
            to[m] += va[e] * from[m];
        }
        for (PetscInt i = 0; i < ns * nm; ++i)
          pr[i] = -omega * (dinv[r] * pr[i]);
        PetscScalar* own = pr + nm * slot[agg[k]];
        for (int m = 0; m < nm; ++m)
          own[m] += q[static_cast<std::size_t>(r) * nm + m];
      }
      for (PetscInt s = 0; s < ns; ++s)
        slot[S.of(k)[s]] = -1;
    }
  }

  // T_k: the aggregates of the S_j of block k's neighbours j, the column blocks of (A P)'s row k.
  const Lists T = make_lists(blocks, count, [&](PetscInt k, const auto& add) {
    for (PetscInt i = 0; i < N.size(k); ++i) {
      const PetscInt j = N.of(k)[i];
      for (PetscInt s = 0; s < S.size(j); ++s)
        add(S.of(j)[s]);
    }
  });
  std::vector<std::size_t> ap_start(blocks + 1, 0); // block k's rows: bs x |T_k| x nm values
  for (PetscInt k = 0; k < blocks; ++k)
    ap_start[k + 1] = ap_start[k] + static_cast<std::size_t>(bs) * nm * T.size(k);
  NoInitVector<PetscScalar> apv(ap_start[blocks]); // written whole on the threads below
#pragma omp parallel
  {
    std::vector<PetscInt> slot(count, -1);
#pragma omp for schedule(dynamic, 1024)
    for (PetscInt k = 0; k < blocks; ++k) {
      const PetscInt nt = T.size(k);
      for (PetscInt t = 0; t < nt; ++t)
        slot[T.of(k)[t]] = t;
      for (int c = 0; c < bs; ++c) {
        const PetscInt r = bs * k + c;
        PetscScalar* ar = &apv[ap_start[k] + static_cast<std::size_t>(c) * nt * nm];
        std::fill(ar, ar + nt * nm, 0.0);
        for (PetscInt e = ia[r]; e < ia[r + 1]; ++e) {
          const PetscInt col = ja[e], j = col / bs;
          const PetscScalar* pc = &pv[p_start[col]];
          for (PetscInt s = 0; s < S.size(j); ++s) {
            PetscScalar* to = ar + nm * slot[S.of(j)[s]];
            for (int m = 0; m < nm; ++m)
              to[m] += va[e] * pc[nm * s + m];
          }
        }
      }
      for (PetscInt t = 0; t < nt; ++t)
        slot[T.of(k)[t]] = -1;
    }
  }
  petsc_check(MatSeqAIJRestoreArrayRead(A, &va), "MatSeqAIJRestoreArrayRead");
  petsc_check(MatRestoreRowIJ(A, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done),
              "MatRestoreRowIJ");

  // The blocks whose S_k holds aggregate a (ascending), with a's place in S_k.
  std::vector<PetscInt> by_start(count + 1, 0);
  for (PetscInt a : S.id)
    ++by_start[a + 1];
  for (PetscInt a = 0; a < count; ++a)
    by_start[a + 1] += by_start[a];
  std::vector<PetscInt> by_block(S.id.size()), by_place(S.id.size());
  {
    std::vector<PetscInt> fill(by_start.begin(), by_start.end() - 1);
    for (PetscInt k = 0; k < blocks; ++k)
      for (PetscInt s = 0; s < S.size(k); ++s) {
        const PetscInt at = fill[S.of(k)[s]]++;
        by_block[at] = k;
        by_place[at] = s;
      }
  }

  // Coarse block row a = sum over those k of P_k[a]^T (A P)_k.
  std::vector<std::vector<PetscInt>> ac_cols(count);    // aggregates, ascending
  std::vector<std::vector<PetscScalar>> ac_vals(count); // nm rows of |cols| x nm
#pragma omp parallel
  {
    std::vector<PetscInt> slot(count, -1);
#pragma omp for schedule(dynamic, 16)
    for (PetscInt a = 0; a < count; ++a) {
      std::vector<PetscInt>& cols = ac_cols[a];
      for (PetscInt i = by_start[a]; i < by_start[a + 1]; ++i) {
        const PetscInt k = by_block[i];
        for (PetscInt t = 0; t < T.size(k); ++t) {
          const PetscInt b = T.of(k)[t];
          if (slot[b] < 0) slot[b] = 0, cols.push_back(b);
        }
      }
      std::sort(cols.begin(), cols.end());
      const PetscInt nu = static_cast<PetscInt>(cols.size());
      for (PetscInt u = 0; u < nu; ++u)
        slot[cols[u]] = u;
      std::vector<PetscScalar>& acc = ac_vals[a];
      acc.assign(static_cast<std::size_t>(nm) * nu * nm, 0.0); // (m, u, m') at (m nu + u) nm + m'
      for (PetscInt i = by_start[a]; i < by_start[a + 1]; ++i) {
        const PetscInt k = by_block[i], s = by_place[i], nt = T.size(k);
        for (int c = 0; c < bs; ++c) {
          const PetscInt r = bs * k + c;
          const PetscScalar* pr = &pv[p_start[r] + nm * s];
          const PetscScalar* ar = &apv[ap_start[k] + static_cast<std::size_t>(c) * nt * nm];
          for (PetscInt t = 0; t < nt; ++t) {
            const PetscInt u = slot[T.of(k)[t]];
            for (int m = 0; m < nm; ++m) {
              PetscScalar* to = &acc[(static_cast<std::size_t>(m) * nu + u) * nm];
              for (int mp = 0; mp < nm; ++mp)
                to[mp] += pr[m] * ar[nm * t + mp];
            }
          }
        }
      }
      for (PetscInt b : cols)
        slot[b] = -1;
    }
  }
  NoInitVector<PetscScalar>().swap(apv);

  SmoothedGalerkin g;
  Csr p_csr;
  p_csr.ja.resize(p_start[rows]);
  for (PetscInt k = 0; k < blocks; ++k)
    for (int c = 0; c < bs; ++c) {
      PetscInt at = p_start[bs * k + c];
      for (PetscInt s = 0; s < S.size(k); ++s)
        for (int m = 0; m < nm; ++m)
          p_csr.ja[at++] = nm * S.of(k)[s] + m;
    }
  p_csr.ia = std::move(p_start);
  p_csr.va = std::move(pv);
  g.P = csr_matrix_in_place(comm, rows, nm * count, bs, nm, std::move(p_csr));

  const PetscInt crows = nm * count;
  std::vector<PetscInt> ci(crows + 1, 0);
  for (PetscInt a = 0; a < count; ++a)
    for (int m = 0; m < nm; ++m)
      ci[nm * a + m + 1] = ci[nm * a + m] + nm * static_cast<PetscInt>(ac_cols[a].size());
  std::vector<PetscInt> cj(ci[crows]);
  std::vector<PetscScalar> cv(ci[crows]);
  for (PetscInt a = 0; a < count; ++a) {
    const PetscInt nu = static_cast<PetscInt>(ac_cols[a].size());
    for (int m = 0; m < nm; ++m) {
      PetscInt at = ci[nm * a + m];
      for (PetscInt u = 0; u < nu; ++u)
        for (int mp = 0; mp < nm; ++mp, ++at) {
          cj[at] = nm * ac_cols[a][u] + mp;
          cv[at] = ac_vals[a][(static_cast<std::size_t>(m) * nu + u) * nm + mp];
        }
    }
  }
  g.Ac = csr_matrix(comm, crows, crows, nm, nm, ci, cj, cv);
  return g;
}

} // namespace bdem
