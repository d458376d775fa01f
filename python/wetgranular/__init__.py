"""wetgranular: a study store's results, runs, series and snapshots as pandas and NumPy.

    import wetgranular as wg
    store = wg.Store("runs/wetsweep.sqlite")
    points = store.results("demo")        # one row per state point: F_s with its interval
    runs = store.runs("demo")             # one row per run (pandas), as results --runs-table
    dvy = store.series(runs.run_id[0])    # the run's time series: t, dvy, F_e, energies, ...
    snap = store.snapshot(runs.run_id[0]) # positions, velocities, radii, bridges of a frame
    collapse = store.collapse(["demo"])   # F_s L / (8 eps) beside Eq. (15)

Every answer comes from `wetsweep ... --json` (or its CSV), the same truth as the command line:
a run the store withholds stays withheld, and an error is wetsweep's own message. Snapshots are
read from the run's run.h5 (H5MD) with h5py, the run's folder given by the store.
"""
from .store import Store, WetgranularError, find_wetsweep

__all__ = ["Store", "WetgranularError", "find_wetsweep"]
