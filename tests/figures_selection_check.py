"""Fig. 3 and Fig. 2 on a study with more runs than Fig. 3 draws (tests/test_wetsweep_cli.cpp):
every run lands in the CSVs, the figure and the manifest say which runs are drawn and by what
rule, and Fig. 2's profiles are in the centre-of-mass frame. The runs are written here with
h5py, holding only the datasets the two figures read.
  python3 figures_selection_check.py FIGURES_PY WORK_DIR"""
import csv
import importlib.util
import json
import os
import sys

import h5py
import numpy as np

figures_py, work = sys.argv[1], sys.argv[2]
spec = importlib.util.spec_from_file_location("figures", figures_py)
figures = importlib.util.module_from_spec(spec)
spec.loader.exec_module(figures)

DRIFT = 0.34  # every packing drifts as a whole at this v_y


def write_run(path, F, arrested):
    os.makedirs(path, exist_ok=True)
    t = np.linspace(0, 100, 11)
    x = np.linspace(0.5, 9.5, 10)
    with h5py.File(os.path.join(path, "run.h5"), "w") as f:
        o = f.create_group("observables")
        o["series/t"], o["series/F_e"] = t, np.full_like(t, F)
        o["series/dvy"] = np.where(arrested, 0.0, 1.0) * np.ones_like(t)
        o["series/v_com_y"] = np.full_like(t, DRIFT)
        o["steps/F_e"], o["steps/kind"], o["steps/stage"] = [F], [0], [0]
        o["steps/t_start"], o["steps/t_end"], o["steps/arrested"] = [0.0], [100.0], [int(arrested)]
        o["profiles/x"] = x
        o["profiles/v_y"] = (DRIFT + (0.0 if arrested else 0.5) * np.cos(2 * np.pi * x / 10))[None, :]
        o["profiles/dvy_dx"] = np.zeros((1, len(x)))


runs = []
for seed in range(1, 6):  # five bisection chains of six trials: 30 runs against a cap of 24
    theta = 0.010 + 0.0002 * seed
    for j, F in enumerate(np.linspace(0.008, 0.013, 6)):
        run_id = f"{seed:02d}{j:02d}" + "0" * 12
        arrested = F < theta
        write_run(os.path.join(work, "runs", run_id), float(F), arrested)
        runs.append({"run_id": run_id, "dir": os.path.join(work, "runs", run_id), "state": "done",
                     "point": {"model.phi": 0.7, "model.epsilon": 0.01, "model.L": 18},
                     "phi": 0.7, "epsilon": 0.01, "L": 18, "seed": seed,
                     "outcome": "arrested" if arrested else "fluid", "withheld": False})
study = {"name": "many", "file_stem": "many", "measurement": "F_s_bisection", "points": [],
         "runs": runs}
out = os.path.join(work, "fig")
os.makedirs(out, exist_ok=True)
figures.fig3_series(study, out)
figures.fig2_profiles(study, out)

failures = []
with open(os.path.join(out, "many_fig3_dvy_vs_t.csv")) as f:
    rows = list(csv.DictReader(f))
ids = {r["run_id"] for r in rows}
drawn = {r["run_id"] for r in rows if r["drawn"] == "1"}
if len(ids) != 30:
    failures.append(f"fig3 CSV holds {len(ids)} runs, not 30")
if len(drawn) != 10:  # each chain's bracket: its highest arrested and lowest fluid trial
    failures.append(f"fig3 draws {len(drawn)} runs, not the 10 of the five brackets")
note = figures.SHOWN.get("many_fig3_dvy_vs_t", "")
if not note.startswith("10 of 30 runs drawn: per seed, its highest arrested and lowest fluid"):
    failures.append(f"fig3's note: {note!r}")
with open(os.path.join(out, "many_fig3_dvy_vs_t.svg")) as f:
    if "10 of 30 runs drawn" not in f.read():
        failures.append("the fig3 SVG does not say which runs it draws")
with open(os.path.join(out, "many_fig2_profiles.csv")) as f:
    rows = list(csv.DictReader(f))
if len({r["run_id"] for r in rows}) != 30:
    failures.append("fig2 CSV does not hold every run")
if any(abs(float(r["v_y_com_frame"]) - (float(r["v_y"]) - DRIFT)) > 1e-12 for r in rows):
    failures.append("fig2's centre-of-mass frame is not v_y - v_com_y")
arrested_rows = [r for r in rows if r["arrested"] == "1"]
if not arrested_rows or any(abs(float(r["v_y_com_frame"])) > 1e-12 for r in arrested_rows):
    failures.append("an arrested profile does not sit at 0 in the centre-of-mass frame")
if "many_fig2_profiles" not in figures.SHOWN or "of 30 profiles drawn" not in figures.SHOWN["many_fig2_profiles"]:
    failures.append(f"fig2's note: {figures.SHOWN.get('many_fig2_profiles')!r}")
print("\n".join(failures) if failures else "ok")
sys.exit(1 if failures else 0)
