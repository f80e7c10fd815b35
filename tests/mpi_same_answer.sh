#!/bin/sh
# Usage: mpi_same_answer.sh BDEM MPIEXEC SOURCE_DIR WORK_DIR
# `bdem static` on 2 and 3 MPI ranks (solver.type = petsc; each rank solves its part of the
# model) gives the 1-rank nu and E: CG + multigrid to 1e-8 relative, MUMPS's parallel Cholesky to
# 1e-10; the registered particle multigrid picked by name under bdem's prefix is the default one
# (the same 2-rank answer, to round-off); and the result.h5 the ranks write together holds the 1-rank file's particles, bonds
# and parameters, with its displacements. Also: CHOLMOD under mpirun is refused.
set -eu
bdem=$1 mpiexec=$2 src=$3 work=$4
case_file=$src/cases/ucs_t20.toml
sets="--set packing.N=100 --set bonds.ks_ratio=0.2 --set solver.type=petsc"
rm -rf "$work"
mkdir -p "$work"

value() { # value FILE KEY: a number from summary.json
  python3 -c "import json,sys; print(repr(json.load(open(sys.argv[1]))[sys.argv[2]]))" "$1" "$2"
}
compare() { # compare NAME TOL DIR1 DIR2 [KEYS]
  for key in ${5:-nu E}; do
    a=$(value "$3/summary.json" $key)
    b=$(value "$4/summary.json" $key)
    python3 -c "
import os, sys
a, b, tol = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
rel = abs(a - b) / abs(a)
print('%s %s: %s %.15g, %s %.15g, relative difference %.3e (tolerance %g)'
      % (sys.argv[4], sys.argv[5], os.path.basename(sys.argv[6]), a, os.path.basename(sys.argv[7]),
         b, rel, tol))
sys.exit(0 if rel <= tol else 1)" "$a" "$b" "$2" "$1" $key "$3" "$4"
  done
}
run() { # run NAME NP PETSC_OPTIONS [CASE SETS]
  # shellcheck disable=SC2086
  "$mpiexec" -n "$2" --oversubscribe "$bdem" static "${4:-$case_file}" ${5:-$sets} --petsc "$3" \
    --out "$work/$1_np$2" > "$work/$1_np$2.log" 2>&1 || {
    cat "$work/$1_np$2.log"
    echo "FAIL: $1 on $2 ranks"
    exit 1
  }
  [ "$(grep -c '^case ' "$work/$1_np$2.log")" = 1 ] || {
    cat "$work/$1_np$2.log"
    echo "FAIL: $1 on $2 ranks: not exactly one rank printed"
    exit 1
  }
}

for np in 1 2; do
  run gamg $np "-ksp_rtol 1e-12"
  run mumps $np "-ksp_type preonly -pc_type cholesky -pc_factor_mat_solver_type mumps"
done
run gamg 3 "-ksp_rtol 1e-12"
run pmg 2 "-bdem_pc_type bdempmg -bdem_ksp_rtol 1e-12"
# A random packing (CN target, rattlers removed) is relaxed by strips across the ranks, its dGap
# found over them and each block bonded: nothing whole on any rank.
random_sets="--set solver.type=petsc --set packing.width=600 --set packing.height=600"
for np in 1 2 3; do
  run random $np "-ksp_rtol 1e-12" "$src/cases/ucs_random.toml" "$random_sets"
done
compare random 1e-8 "$work/random_np1" "$work/random_np2"
compare random 1e-8 "$work/random_np1" "$work/random_np3" "nu E rattlers_removed particles bonds"
# That packing as a packing file (its result.h5), read by parts: each rank reads its own rows.
file_sets="--set solver.type=petsc --set packing.type=file --set packing.file=$work/random_np1/result.h5"
for np in 1 2 3; do
  run file $np "-ksp_rtol 1e-12" "$src/cases/ucs_random.toml" "$file_sets"
done
compare file 1e-8 "$work/file_np1" "$work/file_np2" "nu E particles bonds"
compare file 1e-8 "$work/file_np1" "$work/file_np3" "nu E particles bonds"
# The punch test (Sec. 3.1.2) is built whole and cut after its walls and pin are set.
for np in 1 2; do
  run punch $np "-ksp_rtol 1e-12" "$src/cases/punch_t100.toml" "--set solver.type=petsc"
done
compare punch 1e-8 "$work/punch_np1" "$work/punch_np2" "punch_force punch_mean_settlement"
# Gravity: each rank loads its owned disks with their weight.
for np in 1 2; do
  run gravity $np "-ksp_rtol 1e-12" "$case_file" "$sets --set loads.gravity=9.81"
done
compare gravity 1e-8 "$work/gravity_np1" "$work/gravity_np2" "nu E top_wall_force"
# The central-force lattice (bonds.law = "central": points with ux, uy only) on the ranks' parts.
for np in 1 2; do
  run central $np "-ksp_rtol 1e-12" "$case_file" \
    "--set packing.N=100 --set bonds.law=central --set solver.type=petsc"
done
compare central 1e-8 "$work/central_np1" "$work/central_np2" "nu E top_wall_force dofs"
compare gamg 1e-8 "$work/gamg_np1" "$work/gamg_np2"
compare gamg 1e-8 "$work/gamg_np1" "$work/gamg_np3"
compare mumps 1e-10 "$work/mumps_np1" "$work/mumps_np2"
compare pmg 1e-14 "$work/gamg_np2" "$work/pmg_np2" "nu E iterations"

# The collective result.h5 (h5py: python3-h5py, which scripts/setup installs).
py=""
for p in /usr/bin/python3 python3; do
  if "$p" -c "import h5py" 2> /dev/null; then py=$p && break; fi
done
[ -n "$py" ] || { echo "FAIL: no python3 with h5py to read result.h5"; exit 1; }
for d in gamg_np2 gamg_np3 random_np2 random_np3 file_np2 file_np3 punch_np2; do
  "$py" "$src/tests/same_result_h5.py" "$work/${d%_np*}_np1/result.h5" "$work/$d/result.h5" 1e-8 || {
    echo "FAIL: $d/result.h5 differs from the 1-rank file"
    exit 1
  }
done
"$py" "$src/tests/same_result_h5.py" "$work/mumps_np1/result.h5" "$work/mumps_np2/result.h5" 1e-10 || {
  echo "FAIL: mumps_np2/result.h5 differs from the 1-rank file"
  exit 1
}

if "$mpiexec" -n 2 --oversubscribe "$bdem" static "$case_file" --set packing.N=20 \
  --out "$work/cholmod_np2" > "$work/cholmod_np2.log" 2>&1; then
  echo "FAIL: CHOLMOD on 2 ranks was not refused"
  exit 1
fi
grep -q "solver.type=petsc" "$work/cholmod_np2.log" || {
  cat "$work/cholmod_np2.log"
  echo "FAIL: the refusal does not name solver.type=petsc"
  exit 1
}
echo "PASS"
