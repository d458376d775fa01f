#!/usr/bin/python3
"""How long arrest takes, against L (issue 9, item 5).

Reads the fixed-force runs of the given studies from a wetsweep store (through `wetsweep
results STUDY --json`) and each run's result.json. An arrested run's arrest time is the start
of the early stop's quiet window (`arrest_time` in result.json: the time since the forcing
began at which its last `arrested_time` tau of low rupture rate began); a run still fluid at
its end is censored at its duration. Prints, per L (and the force relative to the point's F_s
when --fs gives it), the arrest times, their median and 90th percentile, and for each
candidate trial duration D the fraction of the runs that arrest at all (by the longest time
watched) that would still be flowing at D: the chance that a fluid verdict after D is wrong.

  studies/large_L/arrest_times.py --db runs/wetsweep.sqlite STUDY... [--durations 500,1000,2000]
                          [--csv FILE] [--wetsweep build/sweep/wetsweep]
"""
import argparse
import csv
import json
import os
import sys

from study_results import study_results


def runs_of(wetsweep, db, study):
    return study_results("arrest_times", wetsweep, db, study)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("studies", nargs="+")
    ap.add_argument("--db", default="runs/wetsweep.sqlite")
    ap.add_argument("--wetsweep", default=os.path.join(os.path.dirname(__file__), "..", "..", "build",
                                                       "sweep", "wetsweep"))
    ap.add_argument("--durations", default="250,500,1000,2000,4000")
    ap.add_argument("--csv", help="one row per run: L, phi, F_e, seed, arrested, time")
    args = ap.parse_args()
    durations = [float(x) for x in args.durations.split(",")]
    root = os.path.dirname(os.path.abspath(args.db))
    rows = []
    for study in args.studies:
        for run in runs_of(args.wetsweep, args.db, study)["runs"]:
            path = os.path.join(root, run["run_id"], "result.json")
            if run["state"] != "done" or not os.path.exists(path):
                continue
            try:
                res = json.load(open(path))
                spec = json.load(open(os.path.join(root, run["run_id"], "spec.json")))
            except (OSError, ValueError) as e:
                sys.exit(f"arrest_times: {path} or its spec.json: {e}")
            steps = res.get("steps", [])
            if len(steps) != 1 or steps[0]["kind"] != "fixed":
                continue
            st = steps[0]
            arrested = st["state"] == "arrested"
            duration = spec["forcing"]["schedule"][0]["duration"]
            t = st["arrest_time"] if arrested and st["arrest_time"] is not None else duration
            rows.append({"study": study, "L": spec["model"]["L"], "phi": spec["model"]["phi"],
                         "F_e": st["F_e"], "seed": spec["preparation"]["seed"],
                         "arrested": int(arrested), "time": t, "duration": duration,
                         "state": st["state"]})
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()) if rows else ["L"])
            w.writeheader()
            w.writerows(rows)
    by_L = {}
    for r in rows:
        by_L.setdefault((r["phi"], r["L"]), []).append(r)
    print("arrest times of fixed-force runs (tau since the force was switched on)")
    head = "".join(f"  flow@{d:g}" for d in durations)
    print(f"{'phi':>5} {'L':>4} {'runs':>4} {'arr':>4} {'median':>7} {'p90':>7} {'max':>7}{head}")
    for (phi, L), rs in sorted(by_L.items()):
        times = sorted(r["time"] for r in rs if r["arrested"])
        n_arr = len(times)
        def q(p):
            return times[min(n_arr - 1, int(p * n_arr))] if n_arr else float("nan")
        fr = "".join(f"  {sum(t > d for t in times) / n_arr:9.2f}" if n_arr else "        -"
                     for d in durations)
        print(f"{phi:5.2f} {L:4g} {len(rs):4d} {n_arr:4d} {q(0.5):7.0f} {q(0.9):7.0f} "
              f"{(times[-1] if times else float('nan')):7.0f}{fr}")
    print("flow@D: fraction of the arrested runs whose arrest came after D, i.e. that a trial "
          "of duration D would have called fluid")
    return 0


if __name__ == "__main__":
    sys.exit(main())
