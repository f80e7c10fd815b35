#!/bin/sh
# Usage: mpi_faults.sh BDEM MPIEXEC SOURCE_DIR WORK_DIR
# The PETSc path under mpiexec -n 2 fails as CHOLMOD does on one process: a floating or
# hanging cluster is named (exit 3, ids in the whole model's numbering); options that stop
# short of the tolerance exit 3 with the true residual and PETSc's reason; a misspelt option
# exits 2 by name; both hold for options under bdem's prefix (-bdem_ksp_max_it) too; an error on one rank only ends the job with that rank's message, prefixed
# with it, instead of leaving the other rank waiting; a 3D case's pair reading and punch are
# refused. Every run has a timeout.
set -eu
bdem=$1 mpiexec=$2 src=$3 work=$4
case_file=$src/cases/ucs_t20.toml
rm -rf "$work"
mkdir -p "$work"
fail() {
  [ -f "$2" ] && cat "$2"
  echo "FAIL: $1"
  exit 1
}
# T20 lattice (390 disks, ids 0-389) and three bonded disks: ids 390-392, floating to the
# right of the specimen or hanging from the last disk of row 10 on one bond.
python3 - "$work" <<'PY'
import math, sys
h = 20 * math.sqrt(3) / 2
lattice = [(10 + 20 * i + (10 if j % 2 else 0), 10 + j * h) for j in range(20) for i in range(20 - j % 2)]
for name, (x, y) in (("float", (600, 200)), ("hang", (10 + 20 * 19 + 20, 10 + 10 * h))):
    with open("%s/%s.csv" % (sys.argv[1], name), "w") as f:
        f.write("x,y,r\n")
        for p in lattice + [(x, y), (x + 20, y), (x + 10, y + h)]:
            f.write("%.12g,%.12g,10\n" % p)
PY
run() { # run NAME EXPECTED_STATUS ARGS...: bdem static on 2 ranks, at most 120 s
  name=$1 expected=$2
  shift 2
  status=0
  timeout 120 "$mpiexec" -n 2 --oversubscribe "$bdem" static "$case_file" --set solver.type=petsc \
    --out "$work/$name" "$@" > "$work/$name.log" 2>&1 || status=$?
  [ "$status" = "$expected" ] || fail "$name: exit $status, expected $expected" "$work/$name.log"
}
for kind in float hang; do
  for ks in 0 0.2; do
    run "${kind}_ks$ks" 3 --set packing.type=file --set packing.file="$work/$kind.csv" \
      --set bonds.ks_ratio=$ks
    grep -q "bdem: \[rank [01]\] .*mechanism: 3 particles move .*first ids: 390, 391, 392" \
      "$work/${kind}_ks$ks.log" || fail "$kind (ks/kn $ks) not named" "$work/${kind}_ks$ks.log"
  done
done
run max_it 3 --petsc "-ksp_max_it 2"
grep -q "DIVERGED_ITS after 2 iterations: true residual" "$work/max_it.log" ||
  fail "-ksp_max_it 2: no reason or residual" "$work/max_it.log"
run preonly 3 --petsc "-ksp_type preonly -pc_type jacobi"
grep -q "CONVERGED_ITS after 1 iterations: true residual" "$work/preonly.log" ||
  fail "preonly: no reason or residual" "$work/preonly.log"
run misspelt 2 --petsc "-ksp_rtoll 1e-12"
grep -q "never used 1 option: -ksp_rtoll 1e-12" "$work/misspelt.log" ||
  fail "the misspelt option is not named" "$work/misspelt.log"
[ ! -e "$work/misspelt/summary.json" ] || fail "the refused run wrote a summary" "$work/misspelt.log"
run max_it_prefixed 3 --petsc "-bdem_ksp_max_it 2"
grep -q "DIVERGED_ITS after 2 iterations: true residual" "$work/max_it_prefixed.log" ||
  fail "-bdem_ksp_max_it 2: no reason or residual" "$work/max_it_prefixed.log"
run misspelt_prefixed 2 --petsc "-bdem_ksp_rtoll 1e-12"
grep -q "never used 1 option: -bdem_ksp_rtoll 1e-12" "$work/misspelt_prefixed.log" ||
  fail "the misspelt prefixed option is not named" "$work/misspelt_prefixed.log"
# PETSc opens an ASCII monitor file on rank 0 only: rank 0 fails, rank 1 goes on into the solve
# and would wait for rank 0 forever. The job must end with rank 0's reason.
run one_rank 1 --petsc "-ksp_monitor ascii:$work/no_such_folder/monitor.txt"
grep -q "bdem: \[rank 0\] .*Cannot open PetscViewer file" "$work/one_rank.log" ||
  fail "the one-rank error is not reported by its rank" "$work/one_rank.log"
# A 3D case runs under mpirun in the DLSM's energy reading only (tests/mpi_3d_same_answer.sh):
# the pair reading (UMFPACK's LU) and the 3D punch run on one process, refused by key, nothing
# written.
case_file=$src/cases/dlsm_ucs.toml
run three_d_pair 2 --set bonds.dlsm_shear=pair
grep -q 'bonds.dlsm_shear = "pair" (a non-symmetric K, UMFPACK.s LU) runs on one process' \
  "$work/three_d_pair.log" || fail "the 3D pair reading under mpirun is not refused by key" \
  "$work/three_d_pair.log"
[ ! -e "$work/three_d_pair/summary.json" ] ||
  fail "the refused 3D run wrote a summary" "$work/three_d_pair.log"
run three_d_punch 2 --set test.type=punch --set test.plane=strain
grep -q 'test.type = "punch" on a 3D model (packing.type = "cubic") runs on one process' \
  "$work/three_d_punch.log" || fail "the 3D punch under mpirun is not refused by key" \
  "$work/three_d_punch.log"
[ ! -e "$work/three_d_punch/summary.json" ] ||
  fail "the refused 3D punch wrote a summary" "$work/three_d_punch.log"
echo "PASS"
