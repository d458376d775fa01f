#!/usr/bin/python3
"""The shape of the flow just below F_s at two L, on one axis (studies/large_L/NOTES.md,
"Velocity profiles").

Each run's flowing stages after the first (as in studies/fs_estimate/flow_profiles.py) give
v_y(x) and dv_y/dx; each stage is scaled by its own amplitude (v_y by half its range, dv_y/dx by
its mean |value|, which one spiky bin moves little) so that a decaying flow keeps its shape, then averaged over the run's
stages and over the runs of one L. Drawn against x / L beside the Newtonian response to the
cosine force (v_y ~ cos(2 pi x / L)): a plug flow is flat around x = 0 and L/2 and shears only
near L/4 and 3L/4, where the stress of the cosine force is largest.

It prints, per L, the share of the run-averaged |dv_y/dx| within L/8 of the lines L/4 and 3L/4
(0.707 for the cosine) and the width in x of the region that holds 80 % of the shear around
each line (0.295 L for the cosine), with the runs' range, and both for the cosine sampled on the
same bins (the bins are one diameter wide, so at L = 40 a width moves in steps of 0.05 L).

  profile_shapes.py OUT_PREFIX LABEL:RUN_DIR[,RUN_DIR...] ...   (writes OUT_PREFIX.png and .csv)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fs_estimate"))
from flow_profiles import read_profiles  # noqa: E402  (the one reader of a run's stage profiles)


def run_shape(d):
    """(x/L, mean scaled v_y, mean scaled dv_y/dx, L) over a run's flowing stages after the first."""
    r = read_profiles(d, "profile_shapes.py")
    x, vy, rate, arrested, L = r["x"], r["v_y"], r["dvy_dx"], r["arrested"], r["L"]
    stages = [i for i in range(1, len(arrested)) if arrested[i] == 0]
    if not stages:
        sys.exit(f"profile_shapes.py: {d}: no flowing stage after the first")
    v = [(vy[i] - vy[i].mean()) / (0.5 * np.ptp(vy[i])) for i in stages]
    r = [rate[i] / np.abs(rate[i]).mean() for i in stages]
    return x / L, np.mean(v, axis=0), np.mean(r, axis=0), L


def around_lines(u, rate):
    """Per line (1/4, 3/4): signed distance to it in units of L, the half box around it."""
    for centre in (0.25, 0.75):
        d = (u - centre + 0.5) % 1.0 - 0.5
        yield d, np.abs(d) < 0.25


def central_share(u, rate):
    a = np.abs(rate)
    inner = total = 0.0
    for d, half in around_lines(u, rate):
        total += a[half].sum()
        inner += a[half & (np.abs(d) < 0.125)].sum()
    return inner / total


def width80(u, rate):
    """Mean over the two lines of the narrowest symmetric window holding 80 % of |rate|."""
    a = np.abs(rate)
    widths = []
    for d, half in around_lines(u, rate):
        total = a[half].sum()
        for w in np.linspace(0.0, 0.25, 501):
            if a[half & (np.abs(d) <= w)].sum() >= 0.8 * total:
                widths.append(2 * w)
                break
    return float(np.mean(widths))


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    prefix = sys.argv[1]
    fig, (ax_v, ax_r) = plt.subplots(1, 2, figsize=(9, 3.4))
    grid = np.linspace(0, 1, 400)
    ax_v.plot(grid, np.cos(2 * np.pi * grid), color="grey", ls="--", lw=1, label="Newtonian (cosine)")
    ax_r.plot(grid, -0.5 * np.pi * np.sin(2 * np.pi * grid), color="grey", ls="--", lw=1)  # mean |.| 1
    rows = []
    print("label L runs central_share(range) width80/L(range) cosine_on_these_bins(share, width80/L)")
    for arg in sys.argv[2:]:
        label, _, dirs = arg.partition(":")
        shapes = [run_shape(d) for d in dirs.split(",")]
        u, L = shapes[0][0], shapes[0][3]
        v = np.mean([s[1] for s in shapes], axis=0)
        r = np.mean([s[2] for s in shapes], axis=0)
        shares = [central_share(s[0], s[2]) for s in shapes]
        widths = [width80(s[0], s[2]) for s in shapes]
        cosine = -np.sin(2 * np.pi * u)
        print(f"{label} {L:g} {len(shapes)} {central_share(u, r):.3f}({min(shares):.3f}-{max(shares):.3f}) "
              f"{width80(u, r):.3f}({min(widths):.3f}-{max(widths):.3f}) "
              f"{central_share(u, cosine):.3f} {width80(u, cosine):.3f}")
        rows.append([label, L, len(shapes), central_share(u, r), min(shares), max(shares), width80(u, r),
                     min(widths), max(widths), central_share(u, cosine), width80(u, cosine)])
        ax_v.plot(u, v, lw=1.2, label=f"{label} ({len(shapes)} runs)")
        ax_r.plot(u, r, lw=1.2)
    for ax in (ax_v, ax_r):
        ax.set_xlabel("x / L")
        for line in (0.25, 0.75):
            ax.axvline(line, color="grey", lw=0.5, ls=":")
    ax_v.set_ylabel(r"$v_y(x)$ / half its range")
    ax_r.set_ylabel(r"$dv_y/dx$ / its mean $|value|$")
    ax_v.legend(fontsize=7)
    fig.suptitle("flowing stages after the first, each scaled by its own amplitude, averaged", fontsize=8)
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=120)
    with open(prefix + ".csv", "w", newline="") as out:
        w = csv.writer(out)
        w.writerow(["label", "L", "runs", "central_share", "share_min", "share_max", "width80_over_L",
                    "width80_min", "width80_max", "cosine_share", "cosine_width80_over_L"])
        w.writerows(rows)


if __name__ == "__main__":
    main()
