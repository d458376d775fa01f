#!/usr/bin/env python3
"""Speed against error of F_s (issue 13): one plot of the seconds an F_s costs against how far
it lies from the smallest time step's, from the two committed measurements:

  tests/data/fs_dt_ladder.csv   the F_s ladder (studies/time_step/fs_dt_ladder.sh): F_s by bisection per L and
                          dt with the current build (exact bridge events), four seeds, and the
                          worker seconds of each rung;
  studies/time_step/time_to_answer.txt the headline benchmark (studies/time_step/time_to_answer.sh): wall seconds on
                          two cores to F_s from three seeds, old build (c34df60, bridge events
                          at the step's end) and new, and a dt = 2.5e-4 reference at L = 18.

Per L, the error of an F_s is its distance to the reference (the time_to_answer reference where
there is one, else the ladder's smallest dt) with the combined error as the bar: each F_s's
standard error over the seeds, but at least half the bisection tolerance (the rule of the
ladder's verdict, sim/tools/ladder_verdict.h: seeds that all land in one bracket have no spread). The
ladder's cost is its worker seconds per seed times 3 seeds / 2 cores, i.e. what the benchmark's
three-seed, two-core wall time would be if the workers never waited: an estimate, drawn as open
symbols; the benchmark's are measured wall seconds, drawn filled. Rungs with failed trials
(dt = 5e-3: every chain tripped the energy guard) have no F_s and are listed, not drawn.
Usage: /usr/bin/python3 studies/time_step/speed_vs_error.py [--out studies/time_step/speed_vs_error.png]
Prints the table it plots.
"""
import argparse
import csv
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_ladder(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            rows.append({"L": float(r["L"]), "dt": float(r["dt"]), "n": int(r["n"]),
                         "Fs": float(r["Fs"]) if r["Fs"] else None,
                         "se": float(r["Fs_se"]) if r["Fs_se"] else None,
                         "tol": float(r["tolerance"]), "failed": int(r["failed"]),
                         "worker_s": float(r["worker_seconds"])})
    return rows


def read_time_to_answer(path):
    """Rows of the benchmark's table: build, L, dt, wall_s, worker_s, n, F_s, se."""
    rows = []
    pat = re.compile(r"^(\S+)\s+(\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\d+)\s+(\S+)\s+(\S+)")
    with open(path) as f:
        for line in f:
            m = pat.match(line)
            if not m or m.group(1) == "build":
                continue
            rows.append({"build": m.group(1), "L": float(m.group(2)), "dt": float(m.group(3)),
                         "wall_s": float(m.group(4)), "worker_s": float(m.group(5)),
                         "n": int(m.group(6)), "Fs": float(m.group(7)), "se": float(m.group(8))})
    return rows


def main():
    here = os.path.dirname(os.path.abspath(__file__))  # studies/time_step
    root = os.path.dirname(os.path.dirname(here))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ladder", default=os.path.join(root, "tests", "data", "fs_dt_ladder.csv"))
    ap.add_argument("--time-to-answer", default=os.path.join(here, "time_to_answer.txt"))
    ap.add_argument("--out", default=os.path.join(here, "speed_vs_error.png"))
    args = ap.parse_args()
    try:
        ladder = read_ladder(args.ladder)
        bench = read_time_to_answer(args.time_to_answer)
    except (OSError, KeyError, ValueError) as e:  # missing file, missing column, bad number
        sys.exit(f"speed_vs_error: cannot read {args.ladder} / {args.time_to_answer}: {e!r}")
    if not ladder or not bench:
        sys.exit(f"speed_vs_error: no rows in {args.ladder} or {args.time_to_answer}")
    sizes = sorted({r["L"] for r in ladder})
    fig, axes = plt.subplots(1, len(sizes), figsize=(5.2 * len(sizes), 4.2), squeeze=False)
    print(f"{'L':>4} {'source':<22} {'dt':>8} {'seconds':>9} {'F_s':>9} {'error':>10} {'+-':>9}")
    for ax, L in zip(axes[0], sizes):
        ref = [r for r in bench if r["build"] == "reference" and r["L"] == L]
        rungs = sorted([r for r in ladder if r["L"] == L and r["Fs"] is not None],
                       key=lambda r: r["dt"])
        if ref:
            ref_Fs, ref_se, ref_name = ref[0]["Fs"], ref[0]["se"], f"dt {ref[0]['dt']:g} reference"
        else:
            ref_Fs, ref_se, ref_name = rungs[0]["Fs"], rungs[0]["se"], f"ladder dt {rungs[0]['dt']:g}"

        floor = 0.5 * rungs[0]["tol"]  # the same bisection in both measurements

        def point(Fs, se):
            return Fs - ref_Fs, math.hypot(max(se, floor), max(ref_se, floor))

        xs, ys, es = [], [], []
        for r in rungs:
            x = r["worker_s"] / r["n"] * 3 / 2
            y, e = point(r["Fs"], r["se"])
            xs.append(x)
            ys.append(y)
            es.append(e)
            print(f"{L:4g} {'ladder (estimate)':<22} {r['dt']:8.1e} {x:9.1f} {r['Fs']:9.6f} "
                  f"{y:+10.6f} {e:9.6f}")
            ax.annotate(f"{r['dt']:g}", (x, y), textcoords="offset points", xytext=(5, 5),
                        fontsize=8, color="C0")
        ax.errorbar(xs, ys, yerr=es, fmt="o-", mfc="none", color="C0",
                    label="new, exact events: F_s ladder (seconds estimated)")
        for r in ladder:
            if r["L"] == L and r["Fs"] is None:
                print(f"{L:4g} {'ladder':<22} {r['dt']:8.1e}   no F_s: {r['failed']} failed trials")
        styles = {"old": ("s", "C3", "old build (c34df60), step events"),
                  "new": ("o", "C0", "new build, default dt"),
                  "new-dt2.5e-3": ("D", "C2", "new build, dt 2.5e-3")}
        for b in bench:
            if b["L"] != L or b["build"] == "reference":
                continue
            marker, color, label = styles.get(b["build"], ("^", "k", b["build"]))
            y, e = point(b["Fs"], b["se"])
            ax.errorbar([b["wall_s"]], [y], yerr=[e], fmt=marker, color=color,
                        label=f"{label}: measured wall s")
            print(f"{L:4g} {b['build']:<22} {b['dt']:8.1e} {b['wall_s']:9.1f} {b['Fs']:9.6f} "
                  f"{y:+10.6f} {e:9.6f}")
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel("seconds to F_s (3 seeds, 2 cores)")
        ax.set_ylabel(f"F_s - F_s({ref_name})")
        ax.set_title(f"L = {L:g}, phi 0.70, eps 0.01, a = 1/2")
        ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
