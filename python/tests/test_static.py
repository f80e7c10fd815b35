"""bdem.static and its Result against the CLI's run of the same case, to the bit."""
import h5py
import numpy as np
import pytest

import bdem
from conftest import cli, differences, read_json


def test_t20_from_python_is_the_cli_run_to_the_bit(case_dir):
    t20 = case_dir / "ucs_t20.toml"
    status, text = cli("static", t20, "--out", "cli")
    assert status == 0, text
    r = bdem.static(bdem.load_case(t20), out="py")
    assert r.complete and r.folder == "py"
    assert differences(read_json("cli/summary.json"), r.summary) == []
    # summary.json of the Python run is the dict returned.
    assert differences(read_json("py/summary.json"), r.summary) == []
    assert r.summary["nu"] == read_json("cli/summary.json")["nu"]
    # The arrays are the CLI's result.h5, read by h5py.
    with h5py.File("cli/result.h5") as f:
        np.testing.assert_array_equal(r.positions, f["particles/position"][...])
        np.testing.assert_array_equal(r.radii, f["particles/radius"][...])
        np.testing.assert_array_equal(r.bond_pairs, f["bonds/pairs"][...])
        np.testing.assert_array_equal(r.displacement, f["solution/displacement"][...])
        np.testing.assert_array_equal(r.bond_force, f["solution/bond_force"][...])
    n = r.summary["particles"]
    assert r.positions.shape == (n, 2) and r.radii.shape == (n,)
    assert r.bond_pairs.shape == (r.summary["bonds"], 2) and r.bond_pairs.dtype == np.int64
    assert r.displacement.shape == (n, 3)
    assert r.broken is None and r.frames == [] and r.velocity is None


def test_overrides_and_default_out_follow_the_cli(case_dir):
    status, text = cli("static", case_dir / "ucs_t20.toml", "--set", "bonds.ks_ratio=0.2",
                       "--set", "packing.N=10", "--out", "cli")
    assert status == 0, text
    r = bdem.static(case_dir / "ucs_t20.toml", set={"bonds.ks_ratio": 0.2, "packing.N": 10})
    assert r.out == "out/ucs_t20"
    assert differences(read_json("cli/summary.json"), r.summary) == []


def test_a_floating_cluster_raises_solve_error_naming_its_particles(case_dir):
    # The T20 lattice of 6 disks a row and, beside it, a bonded triangle that touches no wall.
    t = bdem.static(case_dir / "ucs_t20.toml", set={"packing.N": 6}, out="t6")
    p, r = t.positions, t.radii
    n = len(r)
    x = np.append(p[:, 0], [200.0, 220.0, 210.0])
    y = np.append(p[:, 1], [40.0, 40.0, 40.0 + 10.0 * np.sqrt(3)])
    c = bdem.case_from_arrays(x, y, np.append(r, [10.0] * 3), file="floating.csv",
                              keys={"bonds.gap": 0.2, "test.type": "ucs"}, name="floating")
    with pytest.raises(bdem.SolveError, match="first ids: %d, %d, %d" % (n, n + 1, n + 2)):
        bdem.static(c, out="py")
    # The CLI says the same of the same case file.
    open("floating.toml", "w").write(c.to_toml())
    with pytest.raises(bdem.SolveError) as e:
        bdem.static("floating.toml", out="py")
    status, text = cli("static", "floating.toml", "--out", "cli")
    assert status == 3
    assert text.strip() == "bdem: " + str(e.value)
    assert str(e.value).startswith("cannot solve floating.toml: the model has a mechanism")


def test_a_petsc_option_without_petsc_is_a_case_error(case_dir):
    with pytest.raises(bdem.CaseError, match="--petsc is for solver.type"):
        bdem.static(case_dir / "ucs_t20.toml", petsc="-ksp_monitor", out="py")


def test_petsc_from_python_and_its_option_errors(case_dir):
    t20 = case_dir / "ucs_t20.toml"
    status, text = cli("static", t20, "--set", "solver.type=petsc", "--out", "cli")
    assert status == 0, text
    r = bdem.static(t20, set={"solver.type": "petsc"}, out="py")
    assert differences(read_json("cli/summary.json"), r.summary) == []
    with pytest.raises(bdem.SolverOptionError) as e:
        bdem.static(t20, set={"solver.type": "petsc"}, petsc="-ksp_rtoll 1e-12", out="bad")
    status, text = cli("static", t20, "--set", "solver.type=petsc", "--petsc", "-ksp_rtoll 1e-12",
                       "--out", "bad")
    assert status == 2 and text.strip() == "bdem: " + str(e.value)
    # The options were for that call only: the next solve has none of them.
    again = bdem.static(t20, set={"solver.type": "petsc"}, out="again")
    assert again.summary["nu"] == r.summary["nu"]
    tight = bdem.static(t20, set={"solver.type": "petsc"}, petsc="-ksp_rtol 1e-13", out="tight")
    assert tight.summary["nu"] == pytest.approx(r.summary["nu"], rel=1e-9)


def test_a_solve_lets_other_python_threads_run(case_dir):
    # Were the GIL held through the solve, this thread would stand still for all of it.
    import threading
    import time
    done = {}

    def solve():
        t0 = time.perf_counter()
        done["r"] = bdem.static(case_dir / "ucs_t20.toml", set={"packing.N": 200}, out="big")
        done["seconds"] = time.perf_counter() - t0

    worker = threading.Thread(target=solve)
    last = time.perf_counter()
    worker.start()
    longest = 0.0
    while worker.is_alive():
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
    worker.join()
    assert done["r"].summary["particles"] > 10000
    # Long enough against Python's thread switch interval (5 ms) for the gap to tell.
    import sys
    assert done["seconds"] > 20 * sys.getswitchinterval()
    assert longest < 0.5 * done["seconds"], (longest, done["seconds"])
