"""bdem.Result: a run's summary and its files' arrays.

The summary is the dict the driver returned (the summary.json it wrote, number for number). The
arrays are read from the run's own files when first asked for, through the extension's HDF5 and
CSV readers (no h5py): HDF5 reads each dataset straight into the numpy array's buffer (the one
copy, out of the file), and the Result keeps it, read-only, so that asking again copies nothing.
They are not views of the driver's memory: the drivers hand back their summaries only, and a
run's state is gone when its command returns.
"""
import os

import numpy as np

from . import _bdem


def _structured(columns):
    """[(name, column)] -> a numpy structured array: numbers as float64, text as str."""
    n = len(columns[0][1]) if columns else 0
    dtype = []
    for name, col in columns:
        if isinstance(col, np.ndarray):
            dtype.append((name, "f8"))
        else:
            dtype.append((name, "U%d" % max([1] + [len(s) for s in col])))
    table = np.zeros(n, dtype=dtype)
    for name, col in columns:
        table[name] = col
    return table


class Result:
    """One command's result. .summary: dict; .out: the folder asked for; .folder: where the files
    are (.out, or .out/partial for a run that did not complete); the arrays below: numpy."""

    def __init__(self, summary, out, summary_file="summary.json"):
        self.summary = summary
        self.out = out
        self.summary_file = summary_file
        incomplete = summary.get("complete") is False or summary.get("stopped_by") == "max_steps"
        self.folder = os.path.join(out, "partial") if incomplete else out
        self._arrays = {}

    def __repr__(self):
        return "<bdem.Result %s in %s>" % (self.summary.get("case", ""), self.folder)

    @property
    def complete(self):
        return self.folder == self.out

    def path(self, name):
        return os.path.join(self.folder, name)

    # --- result.h5 ----------------------------------------------------------------------------
    def dataset(self, name):
        """Any dataset of result.h5 by its path ("/solution/displacement"), read once and kept
        (read-only: np.array(a) for a copy to change)."""
        a = self._arrays.get(name)
        if a is None:
            a = _bdem._read_dataset(self.path("result.h5"), name)
            a.flags.writeable = False
            self._arrays[name] = a
        return a

    @property
    def frames(self):
        """The frame numbers of an explicit run's result.h5 (empty for a static one)."""
        names = _bdem._group_names(self.path("result.h5"), "/frames")
        return sorted(int(n) for n in names if n.isdigit())

    def frame(self, k):
        """Frame k of an explicit run: a dict of its arrays (displacement, velocity, bond_force,
        bond_broken when the bonds can break, ...)."""
        group = "/frames/%d" % k
        return {n: self.dataset(group + "/" + n)
                for n in _bdem._group_names(self.path("result.h5"), group)}

    def _last(self, name):
        """/solution/NAME of a static result, else NAME of the last frame; None where neither."""
        h5 = self.path("result.h5")
        if name in _bdem._group_names(h5, "/solution"):
            return self.dataset("/solution/" + name)
        frames = self.frames
        if frames and name in _bdem._group_names(h5, "/frames/%d" % frames[-1]):
            return self.dataset("/frames/%d/%s" % (frames[-1], name))
        return None

    @property
    def positions(self):
        """n x 2 (disks) or n x 3 (3D points) reference positions."""
        return self.dataset("/particles/position")

    @property
    def radii(self):
        return self.dataset("/particles/radius")

    @property
    def bond_pairs(self):
        """m x 2 particle ids (0-based) of the bonds."""
        return self.dataset("/bonds/pairs")

    @property
    def displacement(self):
        """n x c in the model's layout (disks: ux, uy, theta), at the end of the run."""
        return self._last("displacement")

    @property
    def bond_force(self):
        """m x 3 (normal, shear, moment) at the end of the run."""
        return self._last("bond_force")

    @property
    def velocity(self):
        """n x c at the end of an explicit run (None for a static one)."""
        return self._last("velocity")

    @property
    def broken(self):
        """One flag per bond at the end (0 intact, 1 tension, 2 shear); None where the run's
        bonds cannot break (the file holds no flags)."""
        return self._last("bond_broken")

    @property
    def fragment_ids(self):
        """One id per particle at the end of a run whose bonds can break: the connected pieces
        of the intact bonds, 0 the largest by area (fragments.csv's rows, in its order); None
        where the bonds cannot break."""
        return self._last("fragment")

    # --- tables -------------------------------------------------------------------------------
    def csv(self, name):
        """A CSV table of the run's folder as a numpy structured array."""
        return _structured(_bdem._read_csv(self.path(name)))

    @property
    def history(self):
        """history.csv of an explicit run: one row per history_every steps (step, time,
        wall_force, wall_displacement, nu, E, unbalanced_ratio, ...)."""
        return self.csv("history.csv")

    @property
    def table(self):
        """sweep.csv of a sweep: one row per point."""
        return self.csv("sweep.csv")

    def dataframe(self, name="history.csv"):
        """A CSV table as a pandas DataFrame (needs pandas; without it ImportError says so, and
        self.csv(name), self.history are the same table as a numpy structured array)."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("bdem.Result.dataframe needs pandas, which this Python cannot "
                              "import (%s); r.csv(%r) is the same table as a numpy structured "
                              "array" % (e, name)) from e
        return pandas.DataFrame(self.csv(name))
