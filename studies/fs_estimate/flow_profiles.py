#!/usr/bin/python3
"""Shear bands of the long-lived flowing states below F_s (flow_profiles_L*.json).

The cosine body force F_e cos(2 pi x / L) puts the largest shear stress at x = L/4 and 3L/4
(where the force vanishes); a yield-stress packing shears only where the stress exceeds its
yield stress, so close to F_s the shear rate dv_y/dx concentrates in bands around those two
lines. Per forcing stage (each its own time window) this prints and writes:
  t_end, <Delta v_y> of the stage, max |dv_y/dx|, and the band width: the length of x (in
  units of R_s + R_l = 1, the mean disk diameter) over which |dv_y/dx| exceeds half its
  maximum, per band, averaged over the two bands; and that width over L. For a Newtonian
  fluid (dv_y/dx ~ sin(2 pi x / L)) the width is L/3; an arrested stage's width is noise.
  central_share: the share of |dv_y/dx| (each half of the box around its band's line) that lies
  within L/8 of the line: 0.707 for the Newtonian sine in the continuum, less on the one-diameter
  bins (0.651 at L = 40, 0.689 at L = 120: the summary prints the sine on the run's own bins),
  towards 1 as the shear localises (less noisy than the width, which one spiky bin can halve).
A width that stays at a few diameters while L grows means the flow is localised in bands
whose width does not scale with L.

Last it prints a summary per (L, F_e): per run, the means over its flowing stages after the
first (the first 100 tau start from rest and are broad whatever the state), and over the runs
their mean with a 95 % t interval over runs (seeds are the independent samples; the stages of
one run are not), or the runs' range where there is one run.

Usage: flow_profiles.py OUT_PREFIX RUN_DIR...   (writes OUT_PREFIX.csv and OUT_PREFIX.png)
"""
import csv
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_profiles(run_dir, who):
    """A run's per-stage profiles and verdicts from its run.h5; a clear exit naming the file."""
    path = os.path.join(run_dir, "run.h5")
    try:
        with h5py.File(path, "r") as f:
            r = {k: f["observables/profiles/" + k][:] for k in ("x", "v_y", "dvy_dx")}
            r.update({k: f["observables/steps/" + k][:] for k in ("t_end", "dvy", "arrested", "F_e")})
            r["L"] = float(f["particles/all/box/edges"][0])
    except (OSError, KeyError) as e:
        sys.exit(f"{who}: {path}: cannot read the stage profiles: {e}")
    return r


def band_width(x, rate, L):
    """Half-maximum width of |rate| around L/4 and 3L/4 (periodic in x), and each band's."""
    a = np.abs(rate)
    dx = x[1] - x[0]
    widths = []
    for centre in (0.25 * L, 0.75 * L):
        # the half of the box around this line
        d = (x - centre + 0.5 * L) % L - 0.5 * L
        half = np.abs(d) < 0.25 * L
        if not half.any() or a[half].max() <= 0:
            widths.append(float("nan"))
            continue
        widths.append(float(np.count_nonzero(a[half] >= 0.5 * a[half].max()) * dx))
    return float(np.nanmean(widths)), widths


def central_share(x, rate, L):
    a = np.abs(rate)
    total = inner = 0.0
    for centre in (0.25 * L, 0.75 * L):
        d = (x - centre + 0.5 * L) % L - 0.5 * L
        total += a[np.abs(d) < 0.25 * L].sum()
        inner += a[np.abs(d) < 0.125 * L].sum()
    return float(inner / total) if total > 0 else float("nan")


T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}


def mean_interval(values):
    """Mean with its 95 % t interval over independent values; None where there are fewer than 2."""
    v = np.asarray(values, dtype=float)
    if len(v) < 2:
        return float(v.mean()) if len(v) else float("nan"), None
    half = T975.get(len(v) - 1, 1.96) * v.std(ddof=1) / np.sqrt(len(v))
    return float(v.mean()), (float(v.mean() - half), float(v.mean() + half))


def summary(rows):
    """Per (L, F_e): each run's flowing-stage means, then their mean over runs."""
    runs = {}
    for r in rows:
        runs.setdefault((r[1], r[2]), {}).setdefault(r[0], []).append(r)
    print("\nsummary per (L, F_e): flowing stages after the first; over runs, mean [95 % t interval]")
    print("L F_e runs flowing_tau(per run) band_width band_width/L central_share sine_share_on_these_bins")
    for (L, F), by_run in sorted(runs.items()):
        life, width, ratio, share = [], [], [], []
        for stages in by_run.values():
            flowing = [s for s in stages[1:] if s[5] == 0]
            life.append(100.0 * sum(1 for s in stages if s[5] == 0))
            if not flowing:
                continue
            width.append(np.mean([s[9] for s in flowing]))
            ratio.append(np.mean([s[10] for s in flowing]))
            share.append(np.mean([s[11] for s in flowing]))

        def fmt(values):
            m, ci = mean_interval(values)
            return f"{m:.3g} [{ci[0]:.3g}, {ci[1]:.3g}]" if ci else f"{m:.3g} (one run)"
        n = 2 * int(round(L / 2))  # the engine's bins of output.bin_width 1, centred at k L / n
        bins = np.arange(n) * (L / n)
        sine = np.sin(2 * np.pi * bins / L)
        print(f"{L:g} {F:.6g} {len(by_run)} {','.join(f'{t:g}' for t in life)} | {fmt(width)} | "
              f"{fmt(ratio)} | {fmt(share)} | {central_share(bins, sine, L):.3f}")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    prefix, dirs = sys.argv[1], sys.argv[2:]
    rows = []
    fig, axes = plt.subplots(len(dirs), 2, figsize=(9, 2.6 * len(dirs)), squeeze=False)
    for k, d in enumerate(dirs):
        r = read_profiles(d, "flow_profiles.py")
        x, vy, rate, L = r["x"], r["v_y"], r["dvy_dx"], r["L"]
        t_end, dvy, arrested, F = r["t_end"], r["dvy"], r["arrested"], r["F_e"]
        n = len(t_end)
        cmap = plt.get_cmap("viridis")
        for i in range(n):
            w, (w1, w2) = band_width(x, rate[i], L)
            rows.append([os.path.basename(d.rstrip("/")), L, F[i], t_end[i], dvy[i], int(arrested[i]),
                         float(np.abs(rate[i]).max()), w1, w2, w, w / L,
                         central_share(x, rate[i], L)])
            c = cmap(i / max(1, n - 1))
            axes[k][0].plot(x, vy[i], color=c, lw=0.8)
            axes[k][1].plot(x, rate[i], color=c, lw=0.8)
        axes[k][0].set_ylabel(r"$v_y(x)$")
        axes[k][1].set_ylabel(r"$dv_y/dx$")
        axes[k][0].set_title(f"L = {L:g}, F_e = {F[0]:.4g}, {os.path.basename(d.rstrip('/'))}",
                             fontsize=8)
        for ax in axes[k]:
            for line in (0.25 * L, 0.75 * L):
                ax.axvline(line, color="grey", lw=0.5, ls=":")
    for ax in axes[-1]:
        ax.set_xlabel(r"$x$ ($R_s + R_l$)")
    fig.suptitle("one curve per 100 tau stage, early (dark) to late (light); dotted: x = L/4, 3L/4",
                 fontsize=8)
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=120)
    header = ["run", "L", "F_e", "t_end", "dvy", "arrested", "max_rate", "band1_width",
              "band2_width", "band_width", "band_width_over_L", "central_share"]
    with open(prefix + ".csv", "w", newline="") as out:
        w = csv.writer(out)
        w.writerow(header)
        w.writerows(rows)
    print(" ".join(header))
    for r in rows:
        print(" ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in r))
    summary(rows)


if __name__ == "__main__":
    main()
