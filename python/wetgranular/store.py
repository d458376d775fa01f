"""The store, through wetsweep (see the package's docstring)."""
import io
import json
import os
import shutil
import subprocess

import sys

try:
    import numpy as np
    import pandas as pd
except ModuleNotFoundError as missing:  # name the interpreter and the fix, not a bare traceback
    raise ModuleNotFoundError(
        f"wetgranular needs {missing.name}, which {sys.executable} (Python "
        f"{sys.version.split()[0]}) lacks: run wetgranular with Debian's /usr/bin/python3 "
        f"(apt-get install python3-pandas python3-h5py; scripts/setup.sh installs them), or "
        f"install {missing.name} into this interpreter") from None


class WetgranularError(RuntimeError):
    """wetsweep refused (a missing store, study or run, a damaged run folder): its message."""

    def __init__(self, message, exit_code):
        super().__init__(message)
        self.exit_code = exit_code


def find_wetsweep():
    """wetsweep: $WETSWEEP, else the one installed beside this package, else the build tree of
    the source tree this package is in (build/sweep/wetsweep), else PATH."""
    if os.environ.get("WETSWEEP"):
        return os.environ["WETSWEEP"]
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        from ._installed import WETSWEEP  # written by cmake --install
        if os.access(WETSWEEP, os.X_OK):
            return WETSWEEP
    except ImportError:
        pass
    built = os.path.join(here, "..", "..", "build", "sweep", "wetsweep")
    if os.access(built, os.X_OK):
        return os.path.normpath(built)
    found = shutil.which("wetsweep")
    if found:
        return found
    raise WetgranularError("wetsweep not found: set WETSWEEP, install the project "
                           "(cmake --install) or build it (scripts/setup.sh)", 2)


class Store:
    """A wetsweep store (its SQLite file)."""

    def __init__(self, db, wetsweep=None):
        self.db = os.fspath(db)
        self.wetsweep = wetsweep or find_wetsweep()
        if not os.path.exists(self.db):
            raise WetgranularError(f"{self.db}: no such store", 2)

    def _run(self, *args):
        p = subprocess.run([self.wetsweep, "--db", self.db, *args], capture_output=True,
                           text=True)
        # results exits 1 when it withholds runs: the answer holds them, named, as the CLI's.
        if p.returncode not in (0, 1) or not p.stdout:
            raise WetgranularError(p.stderr.strip() or f"wetsweep {' '.join(args)} exited "
                                   f"{p.returncode}", p.returncode)
        return p.stdout

    def _json(self, *args):
        text = self._run(*args)
        try:
            return json.loads(text)
        except ValueError as e:  # another program answered where wetsweep should
            raise WetgranularError(f"{self.wetsweep} {' '.join(args)}: not JSON ({e}); "
                                   "is it wetsweep?", 4) from None

    def studies(self):
        """One row per study: its measurement, runs per state, points."""
        return pd.DataFrame(self._json("studies", "--json"))

    def results(self, study):
        """One row per state point (results STUDY --json's points): phi, epsilon, L, the
        F_s and F_f estimates with their intervals, Eq. (15)'s F_s. Only a
        threshold_model.statistical of True makes [threshold_model.F_s_low, F_s_high] a 95 %
        interval; otherwise it is the hull of the seeds' brackets (threshold_model.note).
        F_f likewise: fluidization_model.F_f, F_f_low, F_f_high and .statistical, a parent's
        branches counted as one packing."""
        answer = self._json("results", study, "--json")
        df = pd.json_normalize(answer.get("points", []))
        df.attrs["withheld"] = answer.get("withheld", [])
        return df

    def runs(self, study, history=False):
        """One row per run (results STUDY --runs-table --json), with every attempt's record in
        `history` if asked."""
        args = ["results", study, "--runs-table", "--json"] + (["--history"] if history else [])
        return pd.json_normalize(self._json(*args), max_level=1)

    def series(self, run, steps=False):
        """A run's time series (or its forcing steps) as wetsweep series prints it: one column
        per quantity; the units in .attrs["units"]."""
        text = self._run("series", run, *(["--steps"] if steps else []))
        comment = text.splitlines()[0] if text.startswith("#") else ""
        # round_trip: pandas' default parser can miss a double's last bit (0.010000000000000002
        # read as 0.01); wetsim prints each value so that it reads back exactly.
        df = pd.read_csv(io.StringIO(text), comment="#", float_precision="round_trip")
        units = comment.split("units: ", 1)[1] if "units: " in comment else ""
        df.attrs["units"] = dict(u.strip().rstrip("]").split(" [", 1)
                                 for u in units.split(", ") if " [" in u)
        return df

    def folder(self, run):
        """The run's folder, as the store keeps it."""
        return self._json("history", run, "--json")["folder"]

    def snapshot(self, run, frame=-1):
        """One snapshot frame of a run (default: the last), read from its run.h5: a dict of
        NumPy arrays by disk id (position, velocity, radius, species, id), the capillary
        bridges as pairs of disk ids, and L, time, step and the frame's index."""
        import h5py

        path = os.path.join(self.folder(run), "run.h5")
        if not os.path.exists(path):
            raise WetgranularError(f"{path}: no such file", 2)
        with h5py.File(path, "r") as f:
            p = "particles/all/"
            frames = f[p + "position/step"].shape[0]
            i = frame + frames if frame < 0 else frame
            if not 0 <= i < frames:
                raise WetgranularError(f"{path}: no frame {frame} (it holds {frames})", 2)
            off = f["connectivity/bridges/offset"][i:i + 2]
            return {
                "frame": i,
                "time": float(f[p + "position/time"][i]),
                "step": int(f[p + "position/step"][i]),
                "L": float(f[p + "box/edges"][0]),
                "id": f[p + "id"][:],
                "position": f[p + "position/value"][i],
                "velocity": f[p + "velocity/value"][i],
                "radius": f[p + "radius"][:],
                "species": f[p + "species"][:],
                "bridges": f["connectivity/bridges/value"][off[0]:off[1]],
            }

    def collapse(self, studies):
        """The data collapse of Eq. (15) over `studies`: one row per point (F_s L / (8 eps)
        against phi with its interval); the fits of B in .attrs["fits"]."""
        answer = self._json("collapse", *studies, "--json")
        df = pd.json_normalize(answer.get("points", []))
        df.attrs["fits"] = {k: v for k, v in answer.items() if k != "points"}
        return df
