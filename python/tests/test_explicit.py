"""bdem.explicit, its progress callback, history, Ctrl-C with a checkpoint, and bdem.resume."""
import csv
import os
import signal
import threading

import numpy as np
import pytest

import bdem
from conftest import cli, differences, read_json


def small(case_dir, **more):
    # explicit.max_steps sets how often the progress hook runs: every max_steps / 200 steps.
    keys = {"packing.N": 8, "explicit.max_steps": 20000}
    keys.update(more)
    return bdem.load_case(case_dir / "ucs_t20.toml", set=keys)


def test_progress_is_called_and_history_is_history_csv(case_dir):
    seen = []
    r = bdem.explicit(small(case_dir), out="py", history_every=5, progress=seen.append)
    assert r.complete and r.summary["converged"]
    assert seen and all(isinstance(p, bdem.ExplicitProgress) for p in seen)
    steps = [p.step for p in seen]
    assert steps == sorted(steps) and steps[-1] <= r.summary["steps"]
    assert seen[0].loading and 0 < seen[0].wall_displacement <= seen[0].target_displacement
    # history.csv read by Python's csv module: the same rows and numbers.
    with open("py/history.csv") as f:
        rows = list(csv.DictReader(f))
    h = r.history
    assert len(h) == len(rows) > 2 and list(h.dtype.names) == list(rows[0].keys())
    for name in h.dtype.names:
        np.testing.assert_array_equal(h[name], [float(row[name]) for row in rows])
    assert np.all(np.diff(h["step"]) == 5) or h["step"][-1] == r.summary["steps"]
    # The end state: the last frame of result.h5.
    assert r.frames == [0, 1]
    n, m = r.summary["particles"], r.summary["bonds"]
    assert r.displacement.shape == (n, 3) and r.velocity.shape == (n, 3)
    assert r.bond_force.shape == (m, 3)
    np.testing.assert_array_equal(r.displacement, r.frame(1)["displacement"])


def test_explicit_from_python_is_the_cli_run(case_dir):
    path = case_dir / "ucs_t20.toml"
    status, text = cli("explicit", path, "--set", "packing.N=8", "--every", "200", "--quiet",
                       "--out", "cli")
    assert status == 0, text
    r = bdem.explicit(path, set={"packing.N": 8}, every=200, out="py")
    assert len(r.frames) > 2
    assert differences(read_json("cli/summary.json"), r.summary) == []


def test_breakable_bonds_give_broken_flags(case_dir):
    c = small(case_dir, **{"bonds.tensile_strength": 1e3, "bonds.cohesion": 1e3,
                           "test.displacement": 0.5, "explicit.max_steps": 3000})
    r = bdem.explicit(c, out="py")
    assert r.broken is not None and r.broken.dtype == np.int8
    assert r.broken.shape == (r.summary["bonds"],)
    assert int(np.count_nonzero(r.broken)) == r.summary["broken_bonds"] > 0


def test_ctrl_c_stops_the_run_and_resume_finishes_it(case_dir):
    c = small(case_dir)
    whole = bdem.explicit(c, out="whole", checkpoint_every=50)
    calls = []

    def interrupt(p):
        calls.append(p.step)
        if p.step >= 200:
            signal.raise_signal(signal.SIGINT)  # what Ctrl-C does

    with pytest.raises(KeyboardInterrupt):
        bdem.explicit(c, out="cut", checkpoint_every=50, progress=interrupt)
    assert os.path.exists("cut/checkpoint.h5") and not os.path.exists("cut/summary.json")
    r = bdem.resume("cut")
    assert r.complete
    assert differences(whole.summary, r.summary) == [] or all(
        "start" in d for d in differences(whole.summary, r.summary))
    np.testing.assert_array_equal(r.displacement, whole.displacement)
    np.testing.assert_array_equal(r.history[-1:], whole.history[-1:])


def test_ctrl_c_without_a_callback_stops_the_solve(case_dir):
    # A run that would go on for a long while, stopped by SIGINT from another thread: the
    # drivers' hook checks for it with the GIL taken back.
    c = small(case_dir, **{"test.velocity": 1e-8, "explicit.max_steps": 2000000})
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            bdem.explicit(c, out="long")
    finally:
        timer.cancel()
    assert not os.path.exists("long/summary.json")


def test_a_time_step_above_the_limit_raises_unstable_time_step(case_dir):
    path = case_dir / "ucs_t20.toml"
    with pytest.raises(bdem.UnstableTimeStep) as e:
        bdem.explicit(path, set={"explicit.dt": 10}, out="py")
    status, text = cli("explicit", path, "--set", "explicit.dt=10", "--quiet", "--out", "cli")
    assert status == 2 and text.strip() == "bdem: " + str(e.value)
    assert "above the stability limit" in str(e.value)


def test_resume_without_a_checkpoint_raises_checkpoint_error():
    os.makedirs("empty")
    with pytest.raises(bdem.CheckpointError, match="empty/checkpoint.h5"):
        bdem.resume("empty")


def test_frames_at_set_times(case_dir):
    r = bdem.explicit(small(case_dir), frame_times=(5.0, 1.0), out="py")
    times = r.dataset("/frames/time")
    steps = r.dataset("/frames/step")
    assert r.frames == [0, 1, 2, 3] and len(times) == 4
    dt = r.summary["dt"]
    # Each set time's frame is the first step reaching it.
    for t, k in ((1.0, 1), (5.0, 2)):
        assert times[k] >= t > times[k] - dt * (1 + 1e-12)
    assert steps[-1] == r.summary["steps"]


def test_history_as_a_dataframe(case_dir):
    pandas = pytest.importorskip("pandas")
    r = bdem.explicit(small(case_dir), out="py")
    df = r.dataframe()
    assert isinstance(df, pandas.DataFrame) and list(df["step"]) == list(r.history["step"])


def test_without_pandas_dataframe_says_what_to_use(case_dir, monkeypatch):
    # As on a machine without pandas (this one may have it): its import fails.
    import builtins
    real_import = builtins.__import__

    def no_pandas(name, *args, **kwargs):
        if name == "pandas":
            raise ImportError("No module named 'pandas'")
        return real_import(name, *args, **kwargs)

    r = bdem.explicit(small(case_dir), out="py")
    monkeypatch.setattr(builtins, "__import__", no_pandas)
    with pytest.raises(ImportError, match=r"needs pandas.*r.csv\('history.csv'\) is the same"):
        r.dataframe()
    monkeypatch.setattr(builtins, "__import__", real_import)
    assert r.history.dtype.names[0] == "step"
