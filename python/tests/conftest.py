"""What the Python module's tests share: the source tree, the CLI they compare against, and a
comparison of summaries to the bit (scripts/same_summaries' rules for what is a timing)."""
import importlib.machinery
import importlib.util
import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("BDEM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("BDEM_BINARY", str(SOURCE / "build" / "release" / "bdem"))


def _same_summaries():
    path = str(SOURCE / "scripts" / "same_summaries")
    loader = importlib.machinery.SourceFileLoader("same_summaries", path)
    spec = importlib.util.spec_from_loader("same_summaries", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


SAME = _same_summaries()


def differences(a, b):
    """Where two summaries differ, numbers to the bit; timings, paths and file names skipped."""
    out = []
    SAME.compare(a, b, "summary", 0.0, out)
    return out


def cli(*args):
    """Runs the bdem CLI; returns (exit status, stdout + stderr)."""
    r = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def read_json(path):
    return json.loads(pathlib.Path(path).read_text())


@pytest.fixture
def case_dir():
    return SOURCE / "cases"


@pytest.fixture(autouse=True)
def _in_tmp(tmp_path, monkeypatch):
    """Every test in its own folder: a default out/<name> lands there."""
    monkeypatch.chdir(tmp_path)
