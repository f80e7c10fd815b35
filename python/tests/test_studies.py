"""bdem.sweep, analyze, calibrate, crosscheck, compare and strength against independent answers."""
import numpy as np
import pytest

import bdem
from conftest import cli, differences, read_json


def test_a_sweep_table_holds_each_point_s_own_solve(case_dir):
    t20 = case_dir / "ucs_t20.toml"
    seen = []
    r = bdem.sweep(t20, vary={"bonds.ks_ratio": [0.0, 0.25, 0.5]}, set={"packing.N": 10},
                   out="sweep", progress=lambda done, total, label: seen.append((done, total)))
    assert seen == [(1, 3), (2, 3), (3, 3)]
    assert r.failed == 0 and len(r.points) == 3
    t = r.table
    assert len(t) == 3 and list(t["status"]) == ["ok"] * 3
    np.testing.assert_array_equal(t["bonds.ks_ratio"], [0.0, 0.25, 0.5])
    for row in t:
        one = bdem.static(t20, set={"packing.N": 10, "bonds.ks_ratio": float(row["bonds.ks_ratio"])},
                          out="one")
        assert row["nu"] == one.summary["nu"] and row["E"] == one.summary["E"]
    # A Case object (no file of its own) sweeps the same.
    c = bdem.load_case(t20, set={"packing.N": 10})
    again = bdem.sweep(c, vary={"bonds.ks_ratio": "0:0.5:0.25"}, out="again")
    np.testing.assert_array_equal(again.table["nu"], t["nu"])


def test_a_sweep_with_a_bad_value_raises_before_any_solve(case_dir):
    with pytest.raises(bdem.CaseError, match="bonds.ks_ratio"):
        bdem.sweep(case_dir / "ucs_t20.toml", vary={"bonds.ks_ratio": [0.2, -1.0]}, out="s")


def test_analyze_gives_the_closed_form_on_the_triangle_lattice(case_dir):
    r = bdem.analyze(case_dir / "ucs_t20.toml", set={"bonds.ks_ratio": 0.2}, out="a")
    assert r.summary is not None and r.out == "a"
    status, text = cli("analyze", case_dir / "ucs_t20.toml", "--set", "bonds.ks_ratio=0.2",
                       "--out", "cli")
    assert status == 0, text
    assert differences(read_json("cli/analysis.json"), r.summary) == []
    ratio = 0.2
    assert r.summary["closed_form"]["nu"] == pytest.approx((1 - ratio) / (3 + ratio), rel=1e-12)
    # The finite specimen's boundary bonds: near the infinite lattice's value, not at it.
    assert abs(r.summary["isotropic"]["nu"] - (1 - ratio) / (3 + ratio)) < 0.01


def test_calibrate_reaches_its_target_as_a_new_static_solve_reads_it(case_dir):
    c = bdem.load_case(case_dir / "ucs_t20.toml", set={"packing.N": 10})
    cal = bdem.calibrate(c, E=2e9, nu=0.2)
    assert isinstance(cal, bdem.Calibration) and cal.reached, cal.message
    check = bdem.static(cal.calibrated, out="check")
    assert abs(check.summary["nu"] - 0.2) <= 1e-3
    assert abs(check.summary["E"] / 2e9 - 1) <= 1e-3
    assert check.summary["nu"] == cal.nu and check.summary["E"] == cal.E
    assert cal.solves == len(cal.log) > 0
    assert cal.ks_ratio == cal.calibrated.get("bonds.ks_ratio")
    assert cal.kn == cal.calibrated.get("bonds.kn")


def test_crosscheck_agrees_on_the_t20(case_dir):
    r = bdem.crosscheck(case_dir / "ucs_t20.toml", set={"packing.N": 8}, out="x")
    assert r.agrees and r.complete
    x = r.summary["crosscheck"]
    assert abs(x["nu_static"] - x["nu_explicit"]) <= x["tolerance"]["nu"]
    assert read_json("x/summary.json")["crosscheck"]["nu_static"] == x["nu_static"]


def test_compare_from_python_is_the_cli_run(case_dir):
    punch = case_dir / "punch_t100.toml"
    keys = {"packing.N": 30, "test.punch_width": 120.0}
    status, text = cli("compare", punch, "--set", "packing.N=30", "--set",
                       "test.punch_width=120.0", "--no-plot", "--out", "cli")
    assert status == 0, text
    r = bdem.compare(punch, set=keys, out="py")
    assert isinstance(r, bdem.Result)
    assert differences(read_json("cli/summary.json"), r.summary) == []
    assert r.positions.shape == (r.summary["dem"]["particles"], 2)
    # A measure line's table: its DEM points are the summary's count.
    line = r.csv(r.summary["lines"][0]["csv"])
    assert len(line) == r.summary["lines"][0]["points"]


def test_strength_from_python_is_the_cli_run(case_dir):
    failure = case_dir / "ucs_failure.toml"
    status, text = cli("strength", failure, "--set", "packing.width=60.0", "--set",
                       "packing.height=120.0", "--no-plot", "--quiet", "--out", "cli")
    assert status == 0, text
    r = bdem.strength(failure, set={"packing.width": 60.0, "packing.height": 120.0}, out="py")
    assert differences(read_json("cli/summary.json"), r.summary) == []
    assert r.summary["ratio"] == r.summary["compressive_strength"] / r.summary["tensile_strength"]
    for run in (r.ucs_failure, r.brazilian):
        assert run.broken is not None
        assert int(np.count_nonzero(run.broken)) == run.summary["broken_bonds"] > 0
        assert len(run.history) > 10
