#!/bin/sh
# Usage: paraview_view.sh BDEM SOURCE_DIR WORK_DIR
# scripts/paraview_view.py in ParaView's Python on a static UCS (disks, bonds, walls) and a small
# rock-cutting run (frames, broken bonds, the cutter; xdmf_readback covers the FEM grid's data):
# each gives a PNG of the view's size with more than the background in it; the cutting run's last
# frame has more black in it (its broken bonds) than its first, where none has broken yet.
# Exit 77 (skipped) without pvpython or pvbatch.
set -eu
bdem=$1 src=$2 work=$3
pv=
for p in pvpython pvbatch; do
  if command -v "$p" > /dev/null 2>&1; then pv=$p; break; fi
done
if [ -z "$pv" ]; then
  echo "SKIP: paraview_view needs pvpython or pvbatch (apt-get install paraview python3-paraview)"
  exit 77
fi
# Debian's ParaView renders through X: without a display, on a virtual one.
x=
if [ -z "${DISPLAY:-}" ]; then
  if command -v xvfb-run > /dev/null 2>&1; then
    x="xvfb-run -a"
  else
    echo "SKIP: paraview_view needs a display or xvfb-run (apt-get install xvfb xauth)"
    exit 77
  fi
fi
rm -rf "$work"
mkdir -p "$work"
cases=$src/cases
"$bdem" static "$cases/ucs_t20.toml" --set packing.N=30 --out "$work/static" > /dev/null
"$bdem" explicit "$cases/cutting_ks02.toml" --set packing.width=120 --set packing.height=60 \
  --set test.cut_depth=10 --set test.cut_length=20 --quiet --out "$work/cutting"
view() { # view RUN PNG [OPTIONS]
  run=$1 png=$2
  shift 2
  # A virtual X server that xvfb-run started but that is not yet answering (a loaded machine)
  # makes ParaView abort with "bad X server connection": only that is tried again, twice.
  for try in 1 2 3; do
    # shellcheck disable=SC2086
    if $x "$pv" "$src/scripts/paraview_view.py" "$work/$run" --png "$png" --size 800 600 "$@" \
      > "$work/view.log" 2>&1; then
      grep "^paraview_view.py" "$work/view.log"
      return 0
    fi
    grep -q "bad X server connection" "$work/view.log" && [ -n "$x" ] && [ "$try" -lt 3 ] || {
      cat "$work/view.log"
      echo "FAIL: paraview_view.py on $run"
      exit 1
    }
    echo "the virtual display was not ready (try $try); again"
  done
}
view static "$work/static.png"
view cutting "$work/cutting_first.png" --time first
view cutting "$work/cutting.png"
/usr/bin/python3 - "$work" <<'PY'
import sys
import matplotlib.image as mpimg
import numpy as np
black = {}
ok = True
for run in ("static", "cutting_first", "cutting"):
    png = "%s/%s.png" % (sys.argv[1], run)
    img = mpimg.imread(png)[:, :, :3]
    drawn = np.mean(np.any(img < 0.99, axis=2))  # the background is white
    black[run] = np.mean(np.all(img < 0.05, axis=2))
    print("%s: %dx%d, %.1f%% drawn, %.3f%% black" % (png, img.shape[1], img.shape[0], 100 * drawn, 100 * black[run]))
    ok = ok and img.shape[:2] == (600, 800) and drawn > 0.05
if not black["cutting"] > black["cutting_first"]:
    print("FAIL: the cut's broken bonds draw no black")
    ok = False
sys.exit(0 if ok else 1)
PY
