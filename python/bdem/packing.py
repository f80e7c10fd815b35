"""Packings from numpy: disks (x, y, r) made in Python, solved as bdem's own packings.

The driver builds its packings from case keys; a packing from Python goes through the CSV path
(packing.type = "file", io/FilePacking): the arrays are written to a CSV file at 17 significant
digits, which reads back to the same doubles, and the case points at it. Bonds then form by the
case's rules (bonds.gap, bonds.target_cn) as for any packing.
"""
import os

import numpy as np

from . import _bdem


def write_packing(path, x, y, r):
    """Writes disks as bdem's packing CSV ("x,y,r" rows); returns the absolute path."""
    x, y, r = (np.asarray(a, dtype=float).ravel() for a in (x, y, r))
    if not (len(x) == len(y) == len(r)):
        raise _bdem.CaseError("packing arrays differ in length: x %d, y %d, r %d"
                              % (len(x), len(y), len(r)))
    path = os.path.abspath(os.fspath(path))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    np.savetxt(path, np.column_stack([x, y, r]), delimiter=",", fmt="%.17g", header="x,y,r",
               comments="")
    return path


def case_from_arrays(x, y, r, file, keys=None, name="case", set=None):
    """A case whose packing is the disks (x, y, r), written to `file` (CSV); `keys` (a dict, as
    for bdem.case) gives the other sections (bonds, walls, test, solver)."""
    keys = dict(keys or {})
    packing = dict(keys.pop("packing", {}))
    for k in [k for k in keys if k.startswith("packing.")]:
        packing[k[len("packing."):]] = keys.pop(k)
    packing["type"] = "file"
    packing["file"] = write_packing(file, x, y, r)
    keys["packing"] = packing
    return _bdem.case_from_dict(keys, name, set)
