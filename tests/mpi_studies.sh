#!/bin/sh
# Usage: mpi_studies.sh BDEM MPIEXEC SOURCE_DIR WORK_DIR
# Under mpirun every rank runs the command; one rank speaks. A sweep on 2 ranks prints its report
# once, writes sweep.json once, and gives the 1-rank values; a command that runs one process's
# work (explicit) is refused with a message that says so; a failure on the ranks ends the job
# with its reason.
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

for np in 1 2; do
  PETSC_OPTIONS="-ksp_rtol 1e-12" "$mpiexec" -n $np --oversubscribe "$bdem" sweep "$case_file" \
    --set packing.N=40 --set solver.type=petsc --vary bonds.ks_ratio=0,0.2 --quiet --no-plot \
    --out "$work/sweep_np$np" > "$work/sweep_np$np.log" 2>&1 ||
    fail "sweep on $np ranks" "$work/sweep_np$np.log"
  [ "$(grep -c '^sweep of ' "$work/sweep_np$np.log")" = 1 ] ||
    fail "sweep on $np ranks: the report is not printed exactly once" "$work/sweep_np$np.log"
  # Rank 0 alone writes: no other rank's temporary or copy is left beside the table.
  [ "$(find "$work/sweep_np$np" -name '*.tmp-*' | wc -l)" = 0 ] ||
    fail "sweep on $np ranks left temporaries" "$work/sweep_np$np.log"
done

python3 - "$work/sweep_np1/sweep.json" "$work/sweep_np2/sweep.json" <<'PY'
import json, sys
one, two = (json.load(open(f))["points"] for f in sys.argv[1:3])
assert len(one) == len(two) == 2, (len(one), len(two))
for a, b in zip(one, two):
    for key in ("nu", "E"):
        x, y = a["summary"][key], b["summary"][key]
        rel = abs(x - y) / abs(x)
        print("ks/kn %s %s: 1 rank %.15g, 2 ranks %.15g, relative %.2e" % (a["vary"], key, x, y, rel))
        assert rel <= 1e-8, "2-rank sweep differs from the 1-rank sweep"
PY

if "$mpiexec" -n 2 --oversubscribe "$bdem" explicit "$case_file" --set packing.N=20 \
  --out "$work/explicit_np2" > "$work/explicit_np2.log" 2>&1; then
  fail "explicit on 2 ranks was not refused" "$work/explicit_np2.log"
fi
grep -q "explicit runs on one process" "$work/explicit_np2.log" ||
  fail "the refusal does not say why" "$work/explicit_np2.log"
[ ! -e "$work/explicit_np2" ] || fail "the refused run wrote $work/explicit_np2" "$work/explicit_np2.log"
# A failure on the ranks of a distributed solve (here: result.h5's folder cannot be made) stops
# the whole job with the reason, instead of leaving ranks waiting for each other.
touch "$work/not_a_folder"
if timeout 120 "$mpiexec" -n 2 --oversubscribe "$bdem" static "$case_file" --set packing.N=20 \
  --set solver.type=petsc --out "$work/not_a_folder/out" > "$work/fail_np2.log" 2>&1; then
  fail "a distributed write into a file's path succeeded" "$work/fail_np2.log"
fi
grep -q "cannot create output folder" "$work/fail_np2.log" ||
  fail "the failed distributed write does not say why (or the job hung)" "$work/fail_np2.log"
# A bad packing file read by parts: every rank stops with the one-process message (line and
# fault), wherever the bad line lies, and the job ends instead of waiting.
printf 'x,y,r\n0,0,1\n3,0,1\n6,0,1\n0,3,1\n3,3\n6,3,1\n' > "$work/bad.csv"
if timeout 120 "$mpiexec" -n 3 --oversubscribe "$bdem" static "$src/cases/ucs_random.toml" \
  --set packing.type=file --set packing.file="$work/bad.csv" --set solver.type=petsc \
  --out "$work/bad_file" > "$work/bad_file.log" 2>&1; then
  fail "a bad packing file was read on 3 ranks" "$work/bad_file.log"
fi
grep -q "bad.csv:6: expected 3 fields x, y, r, got 2" "$work/bad_file.log" ||
  fail "the bad packing file's message is not the one-process message" "$work/bad_file.log"
echo "PASS"
