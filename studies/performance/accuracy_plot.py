#!/usr/bin/env python3
"""Error against cost from `wetsim bench accuracy --csv FILE`: one panel per error measure
(energy error per tau, trajectory deviation at t = 1, relative error of <Delta v_y>, energy
balance residual), each curve one scene, exponent and integrator, against wall seconds per tau.
Usage: /usr/bin/python3 studies/performance/accuracy_plot.py ladder.csv out.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(path, out):
    rows = [r for r in csv.DictReader(open(path)) if r["status"] == "ok"]
    panels = [("energy_error_per_tau", "max |dE| / E_kin / tau (repulsion only)"),
              ("trajectory_deviation", "RMS deviation at t = 1 vs dt/16"),
              ("dvy_relative_error", "|<dvy> - <dvy>_ref| / <dvy>_ref (capillary)"),
              ("balance_residual", "|energy balance residual| / throughput")]
    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    for ax, (key, label) in zip(axes.flat, panels):
        curves = {}
        for r in rows:
            if not r[key] or not r["wall_s_per_tau"] or float(r[key]) <= 0:
                continue  # the reference rung has no error of its own
            name = f'{r["scene"]} phi {r["phi"]} a {r["exponent"]} {r["integrator"]}'
            curves.setdefault(name, []).append((float(r["wall_s_per_tau"]), float(r[key]), float(r["dt"])))
        for name, pts in sorted(curves.items()):
            pts.sort()
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", ms=3, label=name)
        ax.set_xlabel("wall seconds per tau (one core)")
        ax.set_ylabel(label)
        if curves:
            ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
