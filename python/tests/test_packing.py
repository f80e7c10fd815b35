"""Packings from numpy: positions in are positions out, and the model is the one bdem builds."""
import numpy as np
import pytest

import bdem
from conftest import differences

T20_KEYS = {"bonds": {"gap": 0.2, "kn": 1e9, "ks_ratio": 0.0, "dwr": 0.0},
            "walls.kn": 1e9, "test": {"type": "ucs", "displacement": 0.01}}


def test_a_packing_from_numpy_round_trips(case_dir):
    rng = np.random.default_rng(7)
    # A triangle lattice of 12 x 12 disks of diameter 20 m, shuffled, radii jittered.
    i, j = np.meshgrid(np.arange(12), np.arange(12))
    x = (20.0 * i + 10.0 * (j % 2)).ravel() + 10.0
    y = (20.0 * np.sqrt(3) / 2 * j).ravel() + 10.0
    order = rng.permutation(x.size)
    x, y = x[order], y[order]
    r = 10.0 * (1 + 1e-9 * rng.random(x.size))
    c = bdem.case_from_arrays(x, y, r, file="disks.csv", keys=T20_KEYS, name="mine")
    assert c.get("packing.type") == "file" and c.name == "mine"
    res = bdem.static(c, out="py")
    assert res.summary["particles"] == x.size
    # Positions in, positions out: the same set of doubles (bdem may order them its way).
    got = res.positions
    key = lambda p: np.lexsort((p[:, 1], p[:, 0]))
    np.testing.assert_array_equal(got[key(got)], np.column_stack([x, y])[key(np.column_stack([x, y]))])
    np.testing.assert_array_equal(np.sort(res.radii), np.sort(r))


def test_the_t20_lattice_from_numpy_solves_as_the_triangle_packing(case_dir):
    t20 = bdem.static(case_dir / "ucs_t20.toml", out="t20")
    p, r = t20.positions, t20.radii
    mine = bdem.case_from_arrays(p[:, 0], p[:, 1], r, file="t20.csv",
                                 keys=dict(T20_KEYS, **{"bonds.shear_lever": "mid_gap",
                                                        "solver.type": "cholmod"}),
                                 name="ucs_t20")
    res = bdem.static(mine, out="py")
    np.testing.assert_array_equal(res.positions, p)
    np.testing.assert_array_equal(res.bond_pairs, t20.bond_pairs)
    np.testing.assert_array_equal(res.displacement, t20.displacement)
    assert res.summary["nu"] == t20.summary["nu"] and res.summary["E"] == t20.summary["E"]


def test_a_bad_packing_says_so():
    with pytest.raises(bdem.CaseError, match="differ in length"):
        bdem.write_packing("p.csv", [0.0, 1.0], [0.0], [1.0, 1.0])
    with pytest.raises(bdem.PackingError, match=r"disks 0 and 1 share their centre \(0.0, 0.0\)"):
        bdem.case_from_arrays([0.0, 0.0], [0.0, 0.0], [1.0, 1.0], file="same.csv",
                              keys=T20_KEYS)
    # The same disks in a file written without the check: the packing reader refuses them.
    path = bdem.write_packing("same.csv", [0.0, 0.0], [0.0, 0.0], [1.0, 1.0])
    c = bdem.case(dict(T20_KEYS, packing={"type": "file", "file": path}))
    with pytest.raises(bdem.Error, match="same.csv"):
        bdem.static(c, out="py")
