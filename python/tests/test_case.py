"""bdem.Case: loading, overrides, dicts, to_toml, and the CLI's messages for bad keys."""
import pytest

import bdem
from conftest import cli


def test_load_case_with_overrides(case_dir):
    c = bdem.load_case(case_dir / "ucs_t20.toml", set={"bonds.ks_ratio": 0.2, "packing.N": 10})
    assert c.name == "ucs_t20" and c.file == str(case_dir / "ucs_t20.toml")
    assert c.get("bonds.ks_ratio") == 0.2
    assert c.get("packing.N") == 10
    assert c.get("bonds.kn") == 1e9
    assert c.get("packing.type") == "triangle"
    assert c.dimension == 2
    # The same override as --set text.
    d = bdem.load_case(case_dir / "ucs_t20.toml", set=["bonds.ks_ratio=0.2", "packing.N=10"])
    assert d.to_toml() == c.to_toml()


def test_a_case_from_a_dict_nested_or_dotted_is_the_file(case_dir):
    f = bdem.load_case(case_dir / "ucs_t20.toml")
    keys = {"packing": {"type": "triangle", "N": 20, "diameter": 20.0, "density": 2700.0},
            "bonds": {"gap": 0.2, "kn": 1e9, "ks_ratio": 0.0, "dwr": 0.0,
                      "shear_lever": "mid_gap"},
            "walls.kn": 1e9, "test.type": "ucs", "test.displacement": 0.01,
            "solver.type": "cholmod"}
    c = bdem.case(keys, name="ucs_t20")
    assert c.name == "ucs_t20" and c.file == "<ucs_t20>"
    assert c.to_toml() == f.to_toml()
    # to_toml reads back to the same case.
    path = "again.toml"
    open(path, "w").write(c.to_toml())
    assert bdem.load_case(path).to_toml() == f.to_toml()


def test_with_set_changes_one_key_only(case_dir):
    # Through to_toml once (which writes every key, packing.rows as the rows it means).
    c = bdem.load_case(case_dir / "ucs_t20.toml").with_set([])
    d = c.with_set({"bonds.ks_ratio": 0.5, "bonds.shear_lever": "radius"})
    assert d.get("bonds.ks_ratio") == 0.5 and c.get("bonds.ks_ratio") == 0.0
    assert d.get("bonds.shear_lever") == "radius"
    changed = [k for k in bdem.case_keys() if c.get(k) != d.get(k)]
    assert changed == ["bonds.ks_ratio", "bonds.shear_lever"]


def test_a_bad_key_raises_case_error_with_the_cli_message(case_dir):
    t20 = case_dir / "ucs_t20.toml"
    with pytest.raises(bdem.CaseError) as e:
        bdem.load_case(t20, set={"bonds.bogus": 1})
    status, text = cli("static", t20, "--set", "bonds.bogus=1", "--out", "o")
    assert status == 2
    assert text.strip() == "bdem: " + str(e.value)
    assert "bonds.bogus" in str(e.value)
    # A value out of range: the same message as the CLI's.
    with pytest.raises(bdem.CaseError) as e:
        bdem.load_case(t20, set={"bonds.kn": -1.0})
    status, text = cli("static", t20, "--set", "bonds.kn=-1.0", "--out", "o")
    assert status == 2 and text.strip() == "bdem: " + str(e.value)


def test_a_bad_key_in_a_dict_names_it():
    with pytest.raises(bdem.CaseError, match="unknown key 'bonds.bogus'"):
        bdem.case({"bonds": {"bogus": 1}})
    with pytest.raises(bdem.CaseError, match="packing.N"):
        bdem.case({"packing.N": "twenty"})
    with pytest.raises(bdem.CaseError, match="unknown key 'nope.key'"):
        bdem.case({}).get("nope.key")


def test_error_classes_derive_from_bdem_error():
    for cls in (bdem.CaseError, bdem.SolveError, bdem.UnstableTimeStep, bdem.CheckpointError,
                bdem.SolverOptionError):
        assert issubclass(cls, bdem.Error)
    assert issubclass(bdem.SolverOptionError, bdem.CaseError)
    assert issubclass(bdem.Error, RuntimeError)
    with pytest.raises(bdem.CaseError, match="missing.toml"):
        bdem.load_case("missing.toml")
