"""cmake --install: the package lands in BDEM_PYTHON_INSTALL_DIR under the prefix and imports
from there (run by ctest, which says where the build is)."""
import os
import pathlib
import subprocess
import sys

import pytest


def test_cmake_install_puts_an_importable_package(tmp_path):
    build = os.environ.get("BDEM_BUILD_DIR")
    if not build:
        pytest.skip("needs BDEM_BUILD_DIR (ctest sets it)")
    site = pathlib.Path(os.environ["BDEM_PYTHON_INSTALL_DIR"])
    if site.is_absolute():
        # Set so by hand: an install there would leave the test's prefix.
        pytest.skip("BDEM_PYTHON_INSTALL_DIR is absolute (%s)" % site)
    prefix = tmp_path / "prefix"
    subprocess.run([os.environ.get("CMAKE_COMMAND", "cmake"), "--install", build, "--prefix",
                    str(prefix)], check=True, capture_output=True)
    site = prefix / site
    names = {p.name for p in (site / "bdem").iterdir()}
    assert {"__init__.py", "packing.py", "results.py"} <= names
    assert any(n.startswith("_bdem.") and n.endswith(".so") for n in names), names
    r = subprocess.run([sys.executable, "-c", "import bdem; print(bdem.__file__)"],
                       env=dict(os.environ, PYTHONPATH=str(site)), capture_output=True, text=True,
                       cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == str(site / "bdem" / "__init__.py")
