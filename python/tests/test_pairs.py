"""Bonds given as pairs (bonds.pairs) from numpy: against Eq. 12 on a lattice whose neighbours
are known by index arithmetic, against the CLI reading the same files, and every bad input
refused with a named exception."""
import numpy as np
import pytest

import bdem
from conftest import cli, differences, read_json

D = 20.0
STIFF = {"bonds": {"kn": 1e9, "ks_ratio": 0.2}, "walls.kn": 1e9,
         "test": {"type": "ucs", "displacement": 0.01}}


def lattice(nx, ny):
    """A triangle lattice of ny rows of nx disks of diameter D (odd rows shifted by D/2), and
    its nearest-neighbour pairs from the indices alone (id = row * nx + column)."""
    j, i = np.divmod(np.arange(nx * ny), nx)
    x = D * i + D / 2 * (j % 2) + D / 2
    y = D * np.sqrt(3) / 2 * j + D / 2
    pairs = []
    for row in range(ny):
        for col in range(nx):
            me = row * nx + col
            if col + 1 < nx:
                pairs.append((me, me + 1))
            if row + 1 < ny:
                # An even row's disk sits between columns col - 1 and col of the row above; an
                # odd row's between col and col + 1.
                for up in ((col - 1, col) if row % 2 == 0 else (col, col + 1)):
                    if 0 <= up < nx:
                        pairs.append((me, (row + 1) * nx + up))
    return x, y, np.full(x.size, D / 2), np.array(pairs)


def as_set(pairs):
    return {(min(a, b), max(a, b)) for a, b in np.asarray(pairs).tolist()}


def without_dgap(diffs):
    # Eq. 12's run reports its dGap (0.2 m); given pairs have none (0).
    return [d for d in diffs if "dgap" not in d]


def test_given_pairs_are_eq12s_bonds_on_a_lattice():
    x, y, r, known = lattice(9, 8)
    rule = bdem.static(bdem.case_from_arrays(x, y, r, file="rule.csv", name="lat",
                                             keys=dict(STIFF, **{"bonds.gap": 0.2})), out="rule")
    # Eq. 12 at dGap = 0.01 d finds exactly the lattice's neighbours.
    assert as_set(rule.bond_pairs) == as_set(known)
    # The same pairs given, shuffled and some reversed: the same model and answer, to the bit.
    rng = np.random.default_rng(3)
    given = known[rng.permutation(len(known))]
    given[::3] = given[::3, ::-1]
    c = bdem.case_from_arrays(x, y, r, file="given.csv", name="lat", keys=STIFF, pairs=given)
    assert c.get("bonds.pairs").endswith("given_pairs.csv") and c.get("bonds.gap") is None
    res = bdem.static(c, out="given")
    np.testing.assert_array_equal(res.bond_pairs, rule.bond_pairs)
    np.testing.assert_array_equal(res.displacement, rule.displacement)
    np.testing.assert_array_equal(res.bond_force, rule.bond_force)
    assert res.summary["nu"] == rule.summary["nu"] and res.summary["E"] == rule.summary["E"]
    assert without_dgap(differences(rule.summary, res.summary)) == []


def survivors(n, pairs):
    """bonds.rattlers = "remove" done by hand: particles on fewer than 2 bonds dropped, again
    and again; the pairs left."""
    alive, pairs = set(range(n)), list(pairs)
    while True:
        degree = {k: 0 for k in alive}
        for a, b in pairs:
            degree[a] += 1
            degree[b] += 1
        loose = {k for k, d in degree.items() if d < 2}
        if not loose:
            return alive, pairs
        alive -= loose
        pairs = [(a, b) for a, b in pairs if a in alive and b in alive]


def test_fewer_pairs_than_eq12_and_rattlers():
    x, y, r, known = lattice(9, 8)
    # Every second bond along the rows dropped; particle 40 keeps one bond only (a rattler).
    keep = [(a, b) for a, b in known.tolist() if not (b == a + 1 and a % 2 == 0)]
    of_40 = [p for p in keep if 40 in p]
    keep = [p for p in keep if 40 not in p] + of_40[:1]
    alive, left = survivors(x.size, keep)
    assert 40 not in alive and len(alive) < x.size - 1  # 40 and the corners it leaves loose
    res = bdem.static(bdem.case_from_arrays(x, y, r, file="few.csv", keys=STIFF,
                                            pairs=keep), out="few")
    assert res.summary["rattlers_removed"] == x.size - len(alive)
    assert res.summary["particles"] == len(alive) and res.summary["bonds"] == len(left)
    # Bonds by their end points (the result's ids are the particles left).
    p = res.positions
    got = {tuple(sorted((tuple(p[a]), tuple(p[b])))) for a, b in res.bond_pairs.tolist()}
    xy = np.column_stack([x, y])
    assert got == {tuple(sorted((tuple(xy[a]), tuple(xy[b])))) for a, b in left}
    # bonds.rattlers = "error" names the first of them.
    with pytest.raises(bdem.CaseError, match="particles have fewer than 2 bonds"):
        bdem.static(bdem.case_from_arrays(x, y, r, file="few.csv", keys=STIFF, pairs=keep,
                                          set={"bonds.rattlers": "error"}), out="err")


def test_a_numpy_packing_with_pairs_is_the_cli_run_of_the_same_files():
    x, y, r, known = lattice(7, 6)
    # The files written by hand (repr round-trips a double), and a case file naming them.
    with open("disks.csv", "w") as f:
        f.write("x,y,r\n" + "".join("%r,%r,%r\n" % t for t in zip(x, y, r)))
    with open("bonds.csv", "w") as f:
        f.write("# i, j\n" + "".join("%d, %d\n" % (a, b) for a, b in known))
    # bdem.write_pairs writes what this file says.
    assert open(bdem.write_pairs("written.csv", known)).read().split() == \
        ["i,j"] + ["%d,%d" % (a, b) for a, b in known]
    with open("hand.toml", "w") as f:
        f.write('[packing]\ntype = "file"\nfile = "disks.csv"\n'
                '[bonds]\npairs = "bonds.csv"\nkn = 1e9\nks_ratio = 0.2\n'
                '[walls]\nkn = 1e9\n[test]\ntype = "ucs"\ndisplacement = 0.01\n')
    for command in (["static"], ["crosscheck", "--quiet"]):
        status, text = cli(*command, "hand.toml", "--out", "cli_" + command[0])
        assert status == 0, text
    mine = bdem.case_from_arrays(x, y, r, file="py.csv", keys=STIFF, pairs=known, name="hand")
    assert differences(read_json("cli_static/summary.json"),
                       bdem.static(mine, out="py").summary) == []
    x_run = bdem.crosscheck(mine, out="py_x")
    assert x_run.agrees
    assert differences(read_json("cli_crosscheck/summary.json"), x_run.summary) == []
    # And the explicit run on the Python case is the explicit run on the hand-written one.
    ex = bdem.explicit(mine, set={"explicit.max_steps": 20000}, out="py_e")
    status, text = cli("explicit", "hand.toml", "--set", "explicit.max_steps=20000", "--quiet",
                       "--out", "cli_e")
    assert status == 0, text
    assert differences(read_json("cli_e/summary.json"), ex.summary) == []


def test_bad_arrays_raise_packing_error():
    x, y, r, known = lattice(4, 4)
    with pytest.raises(bdem.PackingError, match=r"x\[5\] is nan"):
        bdem.case_from_arrays(np.where(np.arange(16) == 5, np.nan, x), y, r, file="a.csv")
    with pytest.raises(bdem.PackingError, match=r"r\[2\] = -1.0: every radius must be > 0"):
        bdem.case_from_arrays(x, y, np.where(np.arange(16) == 2, -1.0, r), file="a.csv")
    with pytest.raises(bdem.PackingError, match="differ in length: x 16, y 15"):
        bdem.case_from_arrays(x, y[1:], r, file="a.csv")
    moved = x.copy()
    moved[1] = x[0] + 0.5 * D  # disk 1 overlaps 0 by half a diameter, and 4 above it
    with pytest.raises(bdem.PackingError, match="disks 0 and 1 overlap by 10 m.*2 pairs do"):
        bdem.case_from_arrays(moved, y, r, file="a.csv")
    same = x.copy()
    same[3], same[7] = x[0], x[0]
    ys = y.copy()
    ys[3], ys[7] = y[0], y[0]
    with pytest.raises(bdem.PackingError, match=r"disks 0 and 3 share their centre .*\(3 disks share"):
        bdem.case_from_arrays(same, ys, r, file="a.csv")
    # Overlaps a user allows: the packing is taken.
    c = bdem.case_from_arrays(moved, y, r, file="a.csv", overlap_tolerance=None)
    assert c.get("packing.type") == "file"
    assert isinstance(bdem.PackingError("x"), bdem.CaseError)


def test_bad_pairs_raise_bond_pairs_error():
    x, y, r, known = lattice(4, 4)
    n = x.size

    def refused(pairs, pattern):
        with pytest.raises(bdem.BondPairsError, match=pattern):
            bdem.case_from_arrays(x, y, r, file="a.csv", keys=STIFF, pairs=pairs)

    refused(np.vstack([known, [[3, n]]]), r"pairs\[%d\] = \(3, 16\): particle id 16 out of "
            r"range: the packing has 16 particles \(ids 0 to 15\)" % len(known))
    refused(np.vstack([[[-1, 2]], known]), r"pairs\[0\] = \(-1, 2\): particle id -1")
    refused(np.vstack([known[:4], [[5, 5]], known[4:]]), r"pairs\[4\] = \(5, 5\) bonds "
            r"particle 5 to itself")
    refused(np.vstack([known, known[2:3, ::-1]]), r"pairs\[%d\] = \(%d, %d\) repeats pairs\[2\]"
            % (len(known), known[2, 1], known[2, 0]))
    refused(known.astype(float), "holds float64: particle ids are integers")
    refused(known.ravel(), r"shape \(%d,\)" % known.size)
    refused([], "shape")
    with pytest.raises(bdem.BondPairsError, match="without pairs"):
        bdem.case_from_arrays(x, y, r, file="a.csv", pairs_file="p.csv")
    assert issubclass(bdem.BondPairsError, bdem.PackingError)
    np.testing.assert_array_equal(bdem.check_pairs(known, n), known)
    assert bdem.check_packing(x, y, r)[0].dtype == np.float64


def test_a_bad_pairs_file_names_its_lines_for_the_cli_and_python():
    x, y, r, known = lattice(4, 4)
    bdem.write_packing("disks.csv", x, y, r)
    lines = ["i,j"] + ["%d,%d" % (a, b) for a, b in known]
    lines[3] = "4, 4"           # line 4: itself
    lines.append("2,99")        # out of range
    lines.append("%d,%d" % (known[0, 1], known[0, 0]))  # repeats line 2
    lines.append("1.5,2")
    open("bad.csv", "w").write("\n".join(lines) + "\n")
    open("bad.toml", "w").write('[packing]\ntype = "file"\nfile = "disks.csv"\n'
                                '[bonds]\npairs = "bad.csv"\n[test]\ntype = "ucs"\n')
    status, text = cli("static", "bad.toml", "--out", "cli")
    assert status == 2, text
    with pytest.raises(bdem.CaseError) as e:
        bdem.static("bad.toml", out="py")
    assert text.strip() == "bdem: " + str(e.value)
    for what in ("bad.csv:4: pair (4, 4) bonds particle 4 to itself",
                 "bad.csv:%d: particle id 99 out of range: the packing has 16 particles"
                 % (len(known) + 2),
                 "bad.csv:%d: pair (%d, %d) repeats line 2" % (len(known) + 3, known[0, 0],
                                                               known[0, 1]),
                 "bad.csv:%d: '1.5' is not an integer particle id" % (len(known) + 4),
                 "4 bad pairs"):
        assert what in str(e.value), (what, str(e.value))


def test_pairs_need_a_packing_file_and_no_gap(case_dir):
    with pytest.raises(bdem.CaseError, match='bonds.pairs.*packing.type = "file"'):
        bdem.load_case(case_dir / "ucs_t20.toml", set={"bonds.pairs": "p.csv"})
    x, y, r, known = lattice(4, 4)
    with pytest.raises(bdem.CaseError, match="bonds.pairs and bonds.gap both given"):
        bdem.case_from_arrays(x, y, r, file="a.csv", keys={"bonds.gap": 0.2}, pairs=known)
    # to_toml writes the pairs' file (absolute) and no gap; it reads back to the same case.
    c = bdem.case_from_arrays(x, y, r, file="a.csv", keys=STIFF, pairs=known)
    open("again.toml", "w").write(c.to_toml())
    assert "\ngap =" not in c.to_toml() and "\npairs = " in c.to_toml()
    assert bdem.load_case("again.toml").to_toml() == c.to_toml()


def test_the_brazilian_test_refuses_pairs():
    # It cuts its disk out of the packing before bonding: the file's ids would name others.
    x, y, r, known = lattice(6, 6)
    c = bdem.case_from_arrays(x, y, r, file="a.csv", keys=STIFF, pairs=known,
                              set={"test.type": "brazilian", "bonds.tensile_strength": 1e6})
    with pytest.raises(bdem.CaseError, match="the Brazilian test cuts its disk out"):
        bdem.explicit(c, out="py")


def test_analyze_sweep_and_calibrate_take_given_pairs_as_eq12s():
    x, y, r, known = lattice(9, 8)
    given = bdem.case_from_arrays(x, y, r, file="g.csv", keys=STIFF, pairs=known, name="lat")
    rule = bdem.case_from_arrays(x, y, r, file="e.csv", keys=dict(STIFF, **{"bonds.gap": 0.2}),
                                 name="lat")
    assert without_dgap(differences(bdem.analyze(rule, out="a_rule").summary,
                                    bdem.analyze(given, out="a_given").summary)) == []
    vary = {"bonds.ks_ratio": [0.1, 0.3]}
    s_rule, s_given = bdem.sweep(rule, vary, out="s_rule"), bdem.sweep(given, vary, out="s_given")
    assert s_given.failed == 0 and len(s_given.table) == 2
    np.testing.assert_array_equal(s_given.table["nu"], s_rule.table["nu"])
    np.testing.assert_array_equal(s_given.table["E"], s_rule.table["E"])
    c_rule, c_given = bdem.calibrate(rule, E=1e9, nu=0.2), bdem.calibrate(given, E=1e9, nu=0.2)
    assert c_given.reached and (c_given.ks_ratio, c_given.kn) == (c_rule.ks_ratio, c_rule.kn)


def test_floppy_particles_removed_from_given_pairs_as_from_eq12s():
    # The lattice and, beside it, a bonded triangle touching no wall: a mechanism that
    # bonds.floppy = "remove" takes out (the pairs of those left renumbered).
    x, y, r, known = lattice(9, 8)
    n = x.size
    x = np.append(x, [300.0, 320.0, 310.0])
    y = np.append(y, [40.0, 40.0, 40.0 + 10.0 * np.sqrt(3)])
    r = np.append(r, [10.0] * 3)
    pairs = np.vstack([known, [[n, n + 1], [n, n + 2], [n + 1, n + 2]]])
    keys = dict(STIFF, **{"bonds.floppy": "remove"})
    rule = bdem.static(bdem.case_from_arrays(x, y, r, file="e.csv", name="fl",
                                             keys=dict(keys, **{"bonds.gap": 0.2})), out="rule")
    given = bdem.static(bdem.case_from_arrays(x, y, r, file="g.csv", name="fl", keys=keys,
                                              pairs=pairs), out="given")
    assert given.summary["floppy_removed"] == 3 and given.summary["particles"] == n
    np.testing.assert_array_equal(given.bond_pairs, known)
    np.testing.assert_array_equal(given.displacement, rule.displacement)
    assert without_dgap(differences(rule.summary, given.summary)) == []
