"""docs/python.md's examples: every ```python block runs (in order, each in a fresh namespace) in a
folder that holds the source tree's cases/, with matplotlib's Agg backend."""
import os
import re

import pytest

from conftest import SOURCE

DOC = SOURCE / "docs" / "python.md"


def blocks():
    text = DOC.read_text()
    found = re.findall(r"^### (.+?)\n.*?^```python\n(.*?)^```", text, re.S | re.M)
    return found


def test_the_doc_has_its_examples():
    titles = [t for t, _ in blocks()]
    assert len(titles) == 6, titles
    assert any("calibration" in t for t in titles)
    assert any("plotted" in t for t in titles)
    assert any("numpy" in t for t in titles)
    assert any("Bonds of your own" in t for t in titles)


@pytest.mark.parametrize("title,code", blocks(), ids=[t for t, _ in blocks()])
def test_an_example_runs(title, code, monkeypatch, tmp_path):
    os.symlink(SOURCE / "cases", tmp_path / "cases")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    exec(compile(code, "%s: %s" % (DOC.name, title), "exec"), {"__name__": "example"})
    if "plotted" in title:
        assert (tmp_path / "out" / "study" / "nu.png").stat().st_size > 1000
