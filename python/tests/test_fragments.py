"""Fragment ids per particle, against the connected pieces of the intact bonds found here with
plain Python; and the arrays a Result keeps."""
import collections

import numpy as np

import bdem


def pieces(n, pairs, intact):
    """The connected components of the intact bonds, by breadth-first search: a list of sets."""
    near = collections.defaultdict(list)
    for (a, b), ok in zip(pairs.tolist(), intact.tolist()):
        if ok:
            near[a].append(b)
            near[b].append(a)
    seen, found = set(), []
    for start in range(n):
        if start in seen:
            continue
        piece, frontier = {start}, [start]
        seen.add(start)
        while frontier:
            for q in near[frontier.pop()]:
                if q not in seen:
                    seen.add(q)
                    piece.add(q)
                    frontier.append(q)
        found.append(piece)
    return found


def test_fragment_ids_are_the_pieces_of_the_intact_bonds(case_dir):
    # Weak bonds crushed far: many broken, pieces of several disks and single ones.
    c = bdem.load_case(case_dir / "ucs_t20.toml",
                       set={"packing.N": 8, "bonds.tensile_strength": 300.0,
                            "bonds.cohesion": 300.0, "test.displacement": 2.0,
                            "explicit.max_steps": 3000})
    r = bdem.explicit(c, out="py")
    ids, broken, pairs = r.fragment_ids, r.broken, r.bond_pairs
    n = r.summary["particles"]
    assert ids.shape == (n,) and ids.dtype == np.int64
    want = pieces(n, pairs, broken == 0)
    got = [set(np.flatnonzero(ids == k).tolist()) for k in range(ids.max() + 1)]
    assert sorted(map(sorted, got)) == sorted(map(sorted, want))
    assert 2 < len(got) == r.summary["fragments"]["count"] < n
    # Numbered as fragments.csv: 0 the largest by area (sum of pi r^2), sizes as the summary's.
    area = [np.pi * np.sum(r.radii[list(g)] ** 2) for g in got]
    assert all(a >= b for a, b in zip(area, area[1:]))
    assert [len(g) for g in got][:20] == r.summary["fragments"]["sizes"][:20]
    np.testing.assert_array_equal(r.csv("fragments.csv")["disks"], [len(g) for g in got])
    # Every frame has them: the first, before anything broke, is one piece.
    first = r.frame(r.frames[0])
    assert np.all(first["fragment"] == 0)


def test_unbreakable_bonds_have_no_fragment_ids(case_dir):
    r = bdem.static(case_dir / "ucs_t20.toml", set={"packing.N": 6}, out="py")
    assert r.fragment_ids is None and r.broken is None


def test_arrays_are_read_once_and_shared_read_only(case_dir):
    r = bdem.static(case_dir / "ucs_t20.toml", set={"packing.N": 6}, out="py")
    u = r.displacement
    assert r.displacement is u and r.dataset("/solution/displacement") is u
    assert not u.flags.writeable and u.flags.c_contiguous and u.base is None
    mine = np.array(u)
    mine[0, 0] = 1.0  # a copy is the user's to change
    assert r.displacement[0, 0] != 1.0
