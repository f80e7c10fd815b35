"""Ctrl-C: an explicit run stopped from Python (KeyboardInterrupt from the progress callback, or
SIGINT sent to a Python process by another) leaves its last checkpoint, which `bdem resume` (the
CLI) and bdem.resume finish as the uninterrupted run."""
import os
import signal
import subprocess
import sys
import textwrap

import bdem
from conftest import cli, differences, read_json


def same_run(whole, resumed):
    # A resumed run's summary says where it started from; everything else is the same.
    return [d for d in differences(whole, resumed) if "start" not in d] == []


def test_keyboard_interrupt_from_the_callback_and_the_cli_resumes(case_dir):
    c = bdem.load_case(case_dir / "ucs_t20.toml",
                       set={"packing.N": 8, "explicit.max_steps": 20000})
    whole = bdem.explicit(c, out="whole", checkpoint_every=50)

    def stop(p):
        if p.step >= 300:
            raise KeyboardInterrupt

    try:
        bdem.explicit(c, out="cut", checkpoint_every=50, progress=stop)
        raise AssertionError("the run was not interrupted")
    except KeyboardInterrupt:
        pass
    assert os.path.exists("cut/checkpoint.h5") and not os.path.exists("cut/summary.json")
    status, text = cli("resume", "cut")
    assert status == 0, text
    assert same_run(whole.summary, read_json("cut/summary.json"))


CHILD = textwrap.dedent("""
    import sys
    import bdem
    case = bdem.load_case(sys.argv[1], set={"packing.N": 8, "test.velocity": 5e-6,
                                            "explicit.max_steps": 10000000})
    def tell(p):
        if p.step >= 4000:
            print("running", p.step, flush=True)
    bdem.explicit(case, out="cut", checkpoint_every=1000, progress=tell)
    print("finished", flush=True)
""")


def test_sigint_to_a_python_process_leaves_a_checkpoint_to_resume(case_dir):
    path = case_dir / "ucs_t20.toml"
    open("child.py", "w").write(CHILD)
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(bdem.__file__)))
    child = subprocess.Popen([sys.executable, "child.py", str(path)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=env)
    line = child.stdout.readline()
    assert line.startswith("running"), (line, child.stderr.read())
    child.send_signal(signal.SIGINT)  # as Ctrl-C in its terminal
    out, err = child.communicate(timeout=120)
    assert child.returncode != 0 and "finished" not in out
    assert err.rstrip().endswith("KeyboardInterrupt"), err
    assert os.path.exists("cut/checkpoint.h5") and not os.path.exists("cut/summary.json")
    # The CLI finishes it as the run that was never interrupted.
    status, text = cli("resume", "cut")
    assert status == 0, text
    whole = bdem.explicit(path, set={"packing.N": 8, "test.velocity": 5e-6,
                                     "explicit.max_steps": 10000000},
                          out="whole", checkpoint_every=1000)
    assert whole.summary["steps"] > 4000
    assert same_run(whole.summary, read_json("cut/summary.json"))


def test_an_explicit_run_in_a_thread_lets_the_others_run(case_dir):
    # Its progress hook takes the GIL back now and then, and gives it up again: the main thread
    # is never held up for more than a small part of the run.
    import threading
    import time
    done = {}
    c = bdem.load_case(case_dir / "ucs_t20.toml",
                       set={"packing.N": 8, "test.velocity": 5e-6, "explicit.max_steps": 10000000})

    def run():
        t0 = time.perf_counter()
        done["r"] = bdem.explicit(c, out="thread", progress=lambda p: None)
        done["seconds"] = time.perf_counter() - t0

    worker = threading.Thread(target=run)
    last = time.perf_counter()
    worker.start()
    longest, turns = 0.0, 0
    while worker.is_alive():
        now = time.perf_counter()
        longest, last, turns = max(longest, now - last), now, turns + 1
    worker.join()
    assert done["r"].summary["converged"]
    assert done["seconds"] > 20 * sys.getswitchinterval()
    assert longest < 0.25 * done["seconds"], (longest, done["seconds"])
    assert turns > 1000


def test_ctrl_c_checkpoints_the_step_it_stopped_at(case_dir):
    # Progress (and so Ctrl-C) every 100 steps, periodic checkpoints every 70: stopped at step
    # 300, the checkpoint is of step 300, not of the periodic one's 280.
    import h5py
    c = bdem.load_case(case_dir / "ucs_t20.toml",
                       set={"packing.N": 8, "explicit.max_steps": 20000})
    whole = bdem.explicit(c, out="whole", checkpoint_every=70)
    seen = []

    def stop(p):
        seen.append(p.step)
        if p.step >= 300:
            raise KeyboardInterrupt

    try:
        bdem.explicit(c, out="cut", checkpoint_every=70, progress=stop)
        raise AssertionError("the run was not interrupted")
    except KeyboardInterrupt:
        pass
    assert seen[-1] == 300
    with h5py.File("cut/checkpoint.h5") as f:
        assert f["integer/run.steps"][...].ravel()[0] == 300
    r = bdem.resume("cut")
    assert same_run(whole.summary, r.summary)
    assert len(r.history) == len(whole.history)
    for name in r.history.dtype.names:
        assert (r.history[name] == whole.history[name]).all(), name
