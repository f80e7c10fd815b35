#pragma once
// Process-level set-up shared by the `bdem` binary and the benchmarks.

namespace bdem {

/// Re-executes the program once with glibc's malloc asking for transparent huge pages
/// (GLIBC_TUNABLES=glibc.malloc.hugetlb=1), unless the tunable or BDEM_SMALL_PAGES is already set.
/// A 1e6-particle solve allocates and touches ~6 GB (bonds, matrix, factor); on 4 kB pages the
/// page faults alone cost seconds on virtual machines. Measured here at 1e6 particles: assembly
/// 1.9 s -> 0.3 s, analysis 2.8 s -> 1.3 s, factorisation 21 s -> 18 s. Returns normally (no
/// re-exec) when it is not needed or not possible.
void use_huge_pages(char** argv);

} // namespace bdem
