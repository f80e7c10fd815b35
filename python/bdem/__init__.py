"""bdem from Python: the solver's commands on cases from files, dicts or numpy packings.

    import bdem
    case = bdem.load_case("cases/ucs_t20.toml", set={"bonds.ks_ratio": 0.2})
    r = bdem.static(case, out="out/t20")
    r.summary["nu"], r.positions, r.displacement

Every command runs the same drivers as the command line (`bdem static`, `bdem explicit`, ...),
without the GIL, writes the same files into `out` (default out/<case name>, as the CLI) and
returns a Result (bdem.results). Errors are bdem.Error's subclasses with the CLI's messages.
docs/python.md has worked examples.
"""
import os
import shutil
import tempfile

from . import _bdem
from ._bdem import (Case, CaseError, CheckpointError, Error, ExplicitProgress, SolveError,
                    SolverOptionError, UnstableTimeStep, case_keys)
from .packing import (BondPairsError, PackingError, case_from_arrays, check_packing,
                      check_pairs, write_pairs, write_packing)
from .results import Result

__all__ = ["BondPairsError", "Calibration", "Case", "CaseError", "CheckpointError", "Error",
           "ExplicitProgress", "PackingError", "SolveError", "SolverOptionError",
           "UnstableTimeStep", "Result", "analyze", "calibrate", "case", "case_from_arrays",
           "case_keys", "check_packing", "check_pairs", "compare", "crosscheck", "explicit",
           "load_case", "resume", "static", "strength", "sweep", "write_pairs", "write_packing"]


def load_case(path, set=None):
    """Reads and checks a case file (a str or os.PathLike); set= overrides keys as --set does:
    {"bonds.ks_ratio": 0.2} (values as TOML values) or ["bonds.ks_ratio=0.2"]."""
    return _bdem.load_case(os.fspath(path), set)


def case(keys, name="case", set=None):
    """A case from a dict of keys, nested ({"bonds": {"kn": 1e9}}) or dotted ({"bonds.kn": 1e9});
    keys not given keep their defaults; an unknown or bad key raises bdem.CaseError."""
    return _bdem.case_from_dict(keys, name, set)


def _case(c, set=None):
    """A Case from a Case, a path or a dict, with `set` applied."""
    if isinstance(c, Case):
        return c.with_set(set) if set else c
    if isinstance(c, dict):
        return case(c, set=set)
    return load_case(os.fspath(c), set)


def _out(c, out, suffix=""):
    return os.fspath(out) if out is not None else "out/" + c.name + suffix


def static(c, out=None, set=None, petsc=None):
    """`bdem static`: the static solve of the case's test. Returns a Result (summary.json,
    result.h5's arrays)."""
    c = _case(c, set)
    out = _out(c, out)
    return Result(_bdem._static(c, out, petsc or ""), out)


def explicit(c, out=None, set=None, every=0, history_every=10, checkpoint_every=0,
             frame_times=(), progress=None):
    """`bdem explicit`: the damped explicit run of the case's test. progress(p) is called now and
    then with a bdem.ExplicitProgress; Ctrl-C (KeyboardInterrupt) stops the run, keeping the
    last OUT/checkpoint.h5 when checkpoint_every > 0, from which bdem.resume(OUT) goes on.
    A run stopped by explicit.max_steps returns its Result from OUT/partial (r.complete False)."""
    c = _case(c, set)
    out = _out(c, out)
    return Result(_bdem._explicit(c, out, every, history_every, checkpoint_every,
                                  list(frame_times), progress), out)


def resume(out, every=None, history_every=None, checkpoint_every=None, progress=None):
    """`bdem resume OUT`: the explicit run from OUT/checkpoint.h5 on, into OUT (intervals as the
    interrupted run had them unless given)."""
    out = os.fspath(out)
    as_run = lambda v: -1 if v is None else v
    return Result(_bdem._resume(out, as_run(every), as_run(history_every),
                                as_run(checkpoint_every), progress), out)


def crosscheck(c, out=None, set=None, progress=None):
    """`bdem crosscheck`: static and explicit solves of the case compared. r.agrees says whether
    they agree within the tolerances (else the summary is in OUT/partial)."""
    c = _case(c, set)
    out = _out(c, out)
    summary, agrees = _bdem._crosscheck(c, out, progress)
    r = Result(summary, out)
    r.agrees = agrees
    return r


def analyze(c, out=None, set=None):
    """`bdem analyze`: the affine (hyper-elastic) tensor of the case's packing and bonds; the
    summary is analysis.json."""
    c = _case(c, set)
    out = _out(c, out)
    return Result(_bdem._analyze(c, out), out, summary_file="analysis.json")


def _vary_specs(vary):
    if isinstance(vary, dict):
        specs = []
        for key, values in vary.items():
            if isinstance(values, str):
                specs.append(key + "=" + values)  # "START:STOP:STEP" or "V1,V2"
            else:
                specs.append(key + "=" + ",".join(_bdem._toml_value(v) for v in values))
        return specs
    return list(vary)


def sweep(c, vary, out=None, set=None, progress=None):
    """`bdem sweep`: static solves over the product of the varied keys' values, e.g.
    vary={"bonds.ks_ratio": [0.2, 0.5], "bonds.target_cn": "5:6:0.5"}. progress(done, total,
    label) after each point. r.table is sweep.csv as a numpy structured array, r.points the
    points (status, vary, summary)."""
    overrides = _bdem._overrides(set) if set is not None else []
    tmp = None
    if isinstance(c, (Case, dict)):
        # The sweep reads its case from a file for every point: the case's complete TOML.
        c = _case(c)
        tmp = tempfile.mkdtemp(prefix="bdem_sweep_")
        path = os.path.join(tmp, c.name + ".toml")
        with open(path, "w") as f:
            f.write(c.to_toml())
    else:
        path = os.fspath(c)
        c = load_case(path, overrides)
    out = _out(c, out, "_sweep")
    try:
        j = _bdem._sweep(path, overrides, _vary_specs(vary), out, progress)
    finally:
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)
    r = Result(j, out, summary_file=None)
    r.points = j["points"]
    r.failed = j["failed"]
    return r


class Calibration:
    """What bdem.calibrate found: .reached, .nu, .E, .ks_ratio, .kn, .log (one entry per solve),
    .calibrated (the case with them, a bdem.Case), .summary (all of it as a dict)."""

    def __init__(self, summary, calibrated):
        self.summary = summary
        self.calibrated = calibrated
        for k in ("reached", "message", "nu", "E", "ks_ratio", "kn", "log", "solves"):
            setattr(self, k, summary[k])

    def __repr__(self):
        return "<bdem.Calibration reached=%s nu=%.6f E=%.6e ks_ratio=%.6f kn=%.6e>" % (
            self.reached, self.nu, self.E, self.ks_ratio, self.kn)


def calibrate(c, E, nu, set=None, plane="stress", modulus="eq30", poisson="eq29"):
    """`bdem calibrate`: ks/kn and kn for target E and nu (plane="strain": E', nu'). Writes no
    files: r.calibrated.to_toml() is the calibrated case file."""
    c = _case(c, set)
    if plane not in ("stress", "strain"):
        raise CaseError("plane must be \"stress\" or \"strain\", got %r" % (plane,))
    summary, calibrated = _bdem._calibrate(c, float(E), float(nu), plane == "strain", modulus,
                                           poisson)
    return Calibration(summary, calibrated)


def compare(c, out=None, set=None):
    """`bdem compare`: the punch problem, particles against the FEM (lines/*.csv in OUT)."""
    c = _case(c, set)
    out = _out(c, out, "_compare")
    return Result(_bdem._compare(c, out), out)


def strength(c, out=None, set=None, every=0, history_every=10, progress=None):
    """`bdem strength`: a UCS to failure and a Brazilian test of the case's material; r.ucs_failure
    and r.brazilian are the two runs' Results."""
    c = _case(c, set)
    out = _out(c, out, "_strength")
    r = Result(_bdem._strength(c, out, every, history_every, progress), out)
    for test in ("ucs_failure", "brazilian"):
        setattr(r, test, Result(r.summary[test], os.path.join(r.folder, test)))
    return r
