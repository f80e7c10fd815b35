"""Packings from numpy: disks (x, y, r) made in Python, solved as bdem's own packings, with bonds
formed by the case's rules or given as pairs of particle ids.

The driver builds its packings from case keys; a packing from Python goes through the CSV path
(packing.type = "file", io/FilePacking): the arrays are written to a CSV file at 17 significant
digits, which reads back to the same doubles, and the case points at it. Bonds then form by the
case's rules (bonds.gap, bonds.target_cn) as for any packing, or, given `pairs`, are those pairs
(bonds.pairs, a CSV file of ids written beside the packing). The arrays are checked here first,
so that a mistake is named by its index in the arrays rather than by a line of a file.
"""
import os

import numpy as np

from . import _bdem


class PackingError(_bdem.CaseError):
    """Arrays that are no packing: lengths that differ, a coordinate or radius that is not a
    finite number (NaN), a radius <= 0, disks that overlap or share a centre."""


class BondPairsError(PackingError):
    """Pairs that are no bonds: not an (m, 2) array of integers, an id out of range, a particle
    paired with itself, a pair given twice (in either order)."""


def _columns(x, y, r):
    cols = []
    for name, a in (("x", x), ("y", y), ("r", r)):
        a = np.asarray(a)
        if a.ndim != 1:
            raise PackingError("%s is an array of shape %s: the packing's arrays are 1-D"
                               % (name, a.shape))
        if not (np.issubdtype(a.dtype, np.floating) or np.issubdtype(a.dtype, np.integer)):
            raise PackingError("%s holds %s, not numbers" % (name, a.dtype))
        cols.append(a.astype(float))
    x, y, r = cols
    if not (len(x) == len(y) == len(r)):
        raise PackingError("packing arrays differ in length: x %d, y %d, r %d"
                           % (len(x), len(y), len(r)))
    return x, y, r


def check_packing(x, y, r, overlap_tolerance=1e-6):
    """The disks as three float64 arrays, or PackingError naming the first bad index: every
    value finite, every radius > 0, no two centres equal, and no two disks overlapping by more
    than overlap_tolerance times the smaller radius (None: overlaps allowed)."""
    x, y, r = _columns(x, y, r)
    if len(x) < 2:
        raise PackingError("a packing needs at least 2 disks, got %d" % len(x))
    for name, a in (("x", x), ("y", y), ("r", r)):
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            raise PackingError("%s[%d] is %r: every coordinate and radius must be a finite "
                               "number (%d not)" % (name, bad[0], a[bad[0]], bad.size))
    bad = np.flatnonzero(r <= 0)
    if bad.size:
        raise PackingError("r[%d] = %r: every radius must be > 0 (%d are not)"
                           % (bad[0], r[bad[0]], bad.size))
    tol = np.inf if overlap_tolerance is None else float(overlap_tolerance)
    found = _bdem._overlapping_pairs(x, y, r, tol)
    shared = [(i, j) for i, j, o in found if o == np.inf]
    if shared:
        i, j = shared[0]
        raise PackingError("disks %d and %d share their centre (%r, %r) (%d disks share one "
                           "with another)" % (i, j, x[i], y[i], len({k for p in shared for k in p})))
    if found:
        i, j, o = found[0]
        raise PackingError("disks %d and %d overlap by %.6g m, more than overlap_tolerance = "
                           "%g of the smaller radius (%.6g m); %d pairs do"
                           % (i, j, o, tol, min(r[i], r[j]), len(found)))
    return x, y, r


def check_pairs(pairs, particles):
    """The bonds as an (m, 2) int64 array, as given, or BondPairsError naming the first bad row:
    integer ids in [0, particles), no particle paired with itself, no pair twice."""
    a = np.asarray(pairs)
    if a.ndim != 2 or a.shape[1] != 2 or a.shape[0] == 0:
        raise BondPairsError("pairs is an array of shape %s: bonds are an (m, 2) array of "
                             "particle ids, m >= 1" % (a.shape,))
    if not np.issubdtype(a.dtype, np.integer):
        raise BondPairsError("pairs holds %s: particle ids are integers" % a.dtype)
    a = a.astype(np.int64)
    out = np.flatnonzero((a < 0).any(axis=1) | (a >= particles).any(axis=1))
    if out.size:
        k = out[0]
        bad = a[k, 0] if not 0 <= a[k, 0] < particles else a[k, 1]
        raise BondPairsError("pairs[%d] = (%d, %d): particle id %d out of range: the packing "
                             "has %d particles (ids 0 to %d); %d pairs are out of range"
                             % (k, a[k, 0], a[k, 1], bad, particles, particles - 1, out.size))
    same = np.flatnonzero(a[:, 0] == a[:, 1])
    if same.size:
        k = same[0]
        raise BondPairsError("pairs[%d] = (%d, %d) bonds particle %d to itself"
                             % (k, a[k, 0], a[k, 1], a[k, 0]))
    lo, hi = a.min(axis=1), a.max(axis=1)
    order = np.lexsort((hi, lo))  # stable: of equal pairs, the earlier row first
    repeat = np.flatnonzero((lo[order][1:] == lo[order][:-1]) & (hi[order][1:] == hi[order][:-1]))
    if repeat.size:
        first, again = sorted((order[repeat[0]], order[repeat[0] + 1]))
        raise BondPairsError("pairs[%d] = (%d, %d) repeats pairs[%d] (in either order); %d "
                             "pairs are repeats" % (again, a[again, 0], a[again, 1], first,
                                                    repeat.size))
    return a


def write_packing(path, x, y, r):
    """Writes disks as bdem's packing CSV ("x,y,r" rows); returns the absolute path."""
    x, y, r = _columns(x, y, r)
    path = os.path.abspath(os.fspath(path))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    np.savetxt(path, np.column_stack([x, y, r]), delimiter=",", fmt="%.17g", header="x,y,r",
               comments="")
    return path


def write_pairs(path, pairs):
    """Writes bonds as bdem's bonds.pairs CSV ("i,j" rows of 0-based ids); returns the
    absolute path."""
    a = np.asarray(pairs)
    path = os.path.abspath(os.fspath(path))
    os.makedirs(os.path.dirname(path), exist_ok=True)
    np.savetxt(path, a.reshape(-1, 2), delimiter=",", fmt="%d", header="i,j", comments="")
    return path


def case_from_arrays(x, y, r, file, keys=None, name="case", set=None, pairs=None,
                     pairs_file=None, overlap_tolerance=1e-6):
    """A case whose packing is the disks (x, y, r), written to `file` (CSV); `keys` (a dict, as
    for bdem.case) gives the other sections (bonds, walls, test, solver). pairs: an (m, 2) array
    of 0-based indices into x, y, r: the bonds (bonds.pairs, written to pairs_file, by default
    FILE with _pairs before its extension) instead of Eq. 12's. The arrays are checked first
    (check_packing, check_pairs): PackingError, BondPairsError."""
    x, y, r = check_packing(x, y, r, overlap_tolerance)
    keys = dict(keys or {})
    packing = dict(keys.pop("packing", {}))
    for k in [k for k in keys if k.startswith("packing.")]:
        packing[k[len("packing."):]] = keys.pop(k)
    packing["type"] = "file"
    packing["file"] = write_packing(file, x, y, r)
    keys["packing"] = packing
    if pairs is not None:
        pairs = check_pairs(pairs, len(x))
        if pairs_file is None:
            stem, ext = os.path.splitext(os.fspath(file))
            pairs_file = stem + "_pairs" + (ext or ".csv")
        keys["bonds.pairs"] = write_pairs(pairs_file, pairs)
    elif pairs_file is not None:
        raise BondPairsError("pairs_file = %r without pairs" % (os.fspath(pairs_file),))
    return _bdem.case_from_dict(keys, name, set)
