"""Every name the package exports is exercised by some test of this folder."""
import pathlib
import re

import bdem

HERE = pathlib.Path(__file__).parent


def test_every_export_is_used_by_a_test():
    text = "".join(p.read_text() for p in HERE.glob("test_*.py") if p.name != "test_bindings.py")
    unused = [name for name in bdem.__all__ if not re.search(r"\bbdem\.%s\b" % name, text)]
    assert unused == []
