#!/usr/bin/python3
"""Usage: same_result_h5.py A/result.h5 B/result.h5 TOLERANCE

Two result.h5 files describe the same solve: identical particles (rows in the whole model's
ids), the same bonds (as a set of pairs: a distributed run writes them in rank order), the same
parameters, and displacements and bond forces equal to TOLERANCE relative to their largest
magnitude; the arrays result.xdmf shows (rotation, the bonds' named forces, the walls) alike. And
the two result.xdmf beside them are the same text: a distributed run describes its file as a serial
one does. Exit 1 with the difference otherwise."""
import os
import sys

import h5py
import numpy as np


NAMED_FORCES = ("solution/bond_normal_force", "solution/bond_shear_force", "solution/bond_moment")


def bonds(f):
    pairs = f["bonds/pairs"][()]
    order = np.lexsort((pairs[:, 1], pairs[:, 0]))
    force = f["solution/bond_force"][()][order]
    named = {k: f[k][()][order] for k in NAMED_FORCES if k in f}
    return pairs[order], force, named


def rel(x, y):
    return np.max(np.abs(x - y)) / max(np.max(np.abs(x)), 1e-300) if x.size else 0.0


a, b = (h5py.File(name, "r") for name in sys.argv[1:3])
tol = float(sys.argv[3])
failures = []
for key in ("particles/position", "particles/radius"):
    if not np.array_equal(a[key][()], b[key][()]):
        failures.append(key + " differs")
for key in ("solution/displacement", "solution/displacement_xyz"):
    d = rel(a[key][()], b[key][()])
    print("%s: relative difference %.3e (tolerance %g)" % (key, d, tol))
    if not d <= tol:
        failures.append(key)
pa, fa, na = bonds(a)
pb, fb, nb = bonds(b)
if pa.shape != pb.shape or not np.array_equal(pa, pb):
    failures.append("bonds/pairs: %d vs %d bonds, or other pairs" % (len(pa), len(pb)))
else:
    d = rel(fa, fb)
    print("solution/bond_force: relative difference %.3e over %d bonds" % (d, len(pa)))
    if not d <= 1e3 * tol:  # forces are differences of displacements: a few digits fewer
        failures.append("solution/bond_force")
    if sorted(na) != sorted(nb):
        failures.append("named bond forces: %s vs %s" % (sorted(na), sorted(nb)))
    for key in set(na) & set(nb):
        if not rel(na[key], nb[key]) <= 1e3 * tol:
            failures.append(key)
for key in ("solution/rotation", "solution/wall_points", "solution/wall_displacement"):
    if (key in a) != (key in b):
        failures.append(key + " in only one file")
    elif key in a and not rel(a[key][()], b[key][()]) <= (tol if key == "solution/rotation" else 0):
        failures.append(key)
xdmf = [os.path.join(os.path.dirname(name), "result.xdmf") for name in sys.argv[1:3]]
if open(xdmf[0]).read() != open(xdmf[1]).read():
    failures.append("result.xdmf differs")
if sorted(a.attrs.keys()) != sorted(b.attrs.keys()) or any(a.attrs[k] != b.attrs[k] for k in a.attrs):
    failures.append("the parameters (root attributes) differ")
if failures:
    print("FAIL: " + "; ".join(failures))
    sys.exit(1)
