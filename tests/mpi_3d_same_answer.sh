#!/bin/sh
# Usage: mpi_3d_same_answer.sh BDEM MPIEXEC SOURCE_DIR WORK_DIR
# `bdem static` of the 3D DLSM UCS (energy reading, solver.type = petsc) on 2 and 3 MPI ranks
# (each rank its slab of lattice planes with 3 bond layers of ghosts, its own rows assembled or
# applied) gives the 1-rank answer, with the assembled operator and with solver.operator =
# "matrix-free", in plane stress and plane strain, at ks/kn = 0.2 and -0.2, on a cube-like block
# (6 x 8 x 6, cut across y) and a flat one (9 x 6 x 4, cut across x): the readings nu, nu_fit,
# nu_fit_z, E, E_fit and the top-platen force to 1e-8 relative, and result.h5 (rank 0's, n x 3)
# with the 1-rank file's particles, bonds and parameters and its displacements to 1e-8 (relative
# L2 and largest difference). A block past its stability limit (4 x 6 x 4 at ks/kn = -0.6) is
# refused on 2 ranks with the 1-rank exit status, never hung; what still runs on one process
# under mpirun (the pair reading, a 3D packing file, CHOLMOD, the 3D punch, explicit) is refused by key or command,
# and more ranks than the lattice has planes across its longest axis by the count. Every run has
# a timeout.
set -eu
bdem=$1 mpiexec=$2 src=$3 work=$4
case_file=$src/cases/dlsm_ucs.toml
rm -rf "$work"
mkdir -p "$work"
fail() {
  [ -f "${2:-}" ] && cat "$2"
  echo "FAIL: $1"
  exit 1
}
py=""
for p in /usr/bin/python3 python3; do
  if "$p" -c "import h5py" 2> /dev/null; then py=$p && break; fi
done
[ -n "$py" ] || fail "no python3 with h5py to read result.h5"

run() { # run NAME NP SETS...: bdem static on NP ranks, at most 120 s, exit 0 and one report
  name=$1 np=$2
  shift 2
  timeout 120 "$mpiexec" -n "$np" --oversubscribe "$bdem" static "$case_file" \
    --set solver.type=petsc "$@" --petsc "-ksp_rtol 1e-12" --out "$work/${name}_np$np" \
    > "$work/${name}_np$np.log" 2>&1 || fail "$name on $np ranks" "$work/${name}_np$np.log"
  [ "$(grep -c '^case ' "$work/${name}_np$np.log")" = 1 ] ||
    fail "$name on $np ranks: not exactly one rank printed" "$work/${name}_np$np.log"
}
same() { # same NAME NP: the NP-rank run gives the 1-rank readings and displacements
  "$py" - "$work/$1_np1" "$work/$1_np$2" <<'PY' || fail "$1 on $2 ranks differs from 1 rank"
import json, sys
import h5py
import numpy as np
a, b = sys.argv[1:3]
ja, jb = (json.load(open(d + "/summary.json")) for d in (a, b))
bad = []
for key in ("nu", "nu_fit", "nu_fit_z", "E", "E_fit", "top_wall_force"):
    # nu_fit_z is 0 in plane strain (uz = 0): then the difference itself (a ratio).
    rel = abs(ja[key] - jb[key]) / (abs(ja[key]) if ja[key] != 0 else 1.0)
    print("%s: %s %.15g against %.15g, relative %.2e" % (b, key, jb[key], ja[key], rel))
    if not rel <= 1e-8:
        bad.append(key)
for key in ("particles", "bonds", "dofs", "plane", "pinned_particles", "measuring_points"):
    if ja[key] != jb[key]:
        bad.append(key)
ua, ub = (h5py.File(d + "/result.h5", "r")["solution/displacement"][()] for d in (a, b))
if ua.shape != ub.shape or ua.ndim != 2 or ua.shape[1] != 3:
    bad.append("displacement shape %s vs %s" % (ua.shape, ub.shape))
else:
    l2 = np.linalg.norm(ua - ub) / np.linalg.norm(ua)
    print("%s: displacement relative L2 %.2e" % (b, l2))
    if not l2 <= 1e-8:
        bad.append("displacement")
if bad:
    print("FAIL: " + ", ".join(bad))
    sys.exit(1)
PY
  "$py" "$src/tests/same_result_h5.py" "$work/$1_np1/result.h5" "$work/$1_np$2/result.h5" 1e-8 ||
    fail "$1 on $2 ranks: result.h5 differs from the 1-rank file"
}

cube="--set packing.nx=6 --set packing.ny=8 --set packing.nz=6"
flat="--set packing.nx=9 --set packing.ny=6 --set packing.nz=4"
for op in assembled matrix-free; do
  for ks in 0.2 -0.2; do
    for np in 1 2; do
      # shellcheck disable=SC2086
      run "cube_${op}_ks$ks" $np $cube --set bonds.ks_ratio=$ks --set solver.operator=$op
    done
    same "cube_${op}_ks$ks" 2
  done
  for plane in stress strain; do
    for np in 1 2 3; do
      # shellcheck disable=SC2086
      run "flat_${op}_$plane" $np $flat --set bonds.ks_ratio=-0.2 --set test.plane=$plane \
        --set solver.operator=$op
    done
    same "flat_${op}_$plane" 2
    same "flat_${op}_$plane" 3
  done
done
for np in 1 2; do
  # shellcheck disable=SC2086
  run cube_strain $np $cube --set test.plane=strain
done
same cube_strain 2

refused() { # refused NAME NP STATUS PATTERN COMMAND SETS...: exit STATUS, PATTERN in the log
  name=$1 np=$2 expected=$3 pattern=$4 command=$5
  shift 5
  status=0
  timeout 120 "$mpiexec" -n "$np" --oversubscribe "$bdem" "$command" "$case_file" "$@" \
    --out "$work/$name" > "$work/$name.log" 2>&1 || status=$?
  [ "$status" = "$expected" ] || fail "$name: exit $status, expected $expected" "$work/$name.log"
  grep -q -- "$pattern" "$work/$name.log" || fail "$name: no \"$pattern\"" "$work/$name.log"
  [ ! -e "$work/$name/summary.json" ] || fail "$name: the refused run wrote a summary"
}
# Past its stability limit: refused with the 1-rank status, by both operators, never hung.
unstable="--set packing.nx=4 --set packing.ny=6 --set packing.nz=4 --set bonds.ks_ratio=-0.6"
for op in assembled matrix-free; do
  status=0
  # shellcheck disable=SC2086
  timeout 120 "$bdem" static "$case_file" $unstable --set solver.type=petsc \
    --set solver.operator=$op --out "$work/unstable_${op}_np1" > "$work/unstable_${op}_np1.log" \
    2>&1 || status=$?
  [ "$status" = 2 ] || [ "$status" = 3 ] ||
    fail "unstable ($op) on 1 rank: exit $status" "$work/unstable_${op}_np1.log"
  # Both say K is not positive definite (one process also locates the mode matrix-free,
  # statics/matrix_free_instability; the ranks' parts do not yet).
  grep -q "cannot solve .*not positive definite" "$work/unstable_${op}_np1.log" ||
    fail "unstable ($op) on 1 rank: no reason" "$work/unstable_${op}_np1.log"
  # shellcheck disable=SC2086
  refused "unstable_${op}_np2" 2 "$status" "cannot solve .*not positive definite" \
    static $unstable --set solver.type=petsc --set solver.operator=$op
done
refused pair 2 2 'bonds.dlsm_shear = "pair"' static --set solver.type=petsc \
  --set bonds.dlsm_shear=pair
refused cholmod 2 2 "solver.type=petsc" static
refused punch 2 2 'test.type = "punch" on a 3D model' static --set solver.type=petsc \
  --set test.type=punch --set test.plane=strain
refused explicit 2 2 "explicit runs on one process" explicit
# A 3D packing file (spheres, bonded by Eq. 12 at bonds.gap) runs on one process (there it solves).
"$py" - "$work" <<'PY'
import sys
with open(sys.argv[1] + "/spheres.csv", "w") as f:
    f.write("x,y,z,r\n")
    for k in range(6 * 8 * 6):
        f.write("%g,%g,%g,10\n" % (10 + 20 * (k % 6), 10 + 20 * (k // 6 % 8), 10 + 20 * (k // 48)))
with open(sys.argv[1] + "/spheres.toml", "w") as f:
    f.write('[packing]\ntype = "file"\nfile = "spheres.csv"\n[bonds]\nlaw = "dlsm"\ngap = 10.0\n'
            '[test]\ntype = "ucs"\n[solver]\ntype = "petsc"\n')
PY
case_file=$work/spheres.toml
timeout 120 "$bdem" static "$case_file" --out "$work/sphere_file_np1" > "$work/sphere_file_np1.log" \
  2>&1 || fail "the 3D packing file on one process" "$work/sphere_file_np1.log"
refused sphere_file 2 2 'packing.type = "file" (a 3D packing file) runs on one process' static
case_file=$src/cases/dlsm_ucs.toml
# More ranks than lattice planes across the longest axis: refused with the count, exit 2.
refused few_planes 3 2 "which has 2 planes: at most that many ranks" static --set solver.type=petsc \
  --set packing.nx=2 --set packing.ny=2 --set packing.nz=2
echo "PASS"
