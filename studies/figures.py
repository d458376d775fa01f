#!/usr/bin/env python3
"""The paper's figures from a wetsweep manifest (written by `wetsweep plot`): each figure as a
PNG plus the CSV of exactly what it shows. Reads run.h5 files with h5py (H5MD layout) and the
state points and collapse fit from the manifest. Prints the path of every file it writes.

Figures (after Rahbari et al., PRE 82, 061305), per study those its "figures" list names, or by
default those its measurement shows (see figures_of):
  fig1  snapshot of disks and bridges (last frame of the first finished run)
  fig2  v_y(x) and dv_y/dx, per forcing step, of the first finished run
  fig3  Delta v_y against time, one curve per run (labelled by its first F_e)
  fig45 Delta v_y per forcing step against F_e (the hysteresis loop for down/up ramps)
  fig6  F_s L/(8 eps) against 1/L           (when the study varies L)
  fig7  F_s L/(8 eps) against phi           (when it varies phi)
  fig8  F_s L/(8 eps) against eps           (when it varies eps)
  fig9  the collapse of Eq. (15) with the fitted B
"""
import csv
import json
import math
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    print(path)


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(path)


def columns(run, group, *names):
    """The named 1D datasets of observables/<group> of a run's run.h5."""
    with h5py.File(os.path.join(run["dir"], "run.h5"), "r") as f:
        return [f[f"observables/{group}/{n}"][()] for n in names]


def done_runs(study):
    return [r for r in study["runs"] if r["state"] == "done" and os.path.exists(os.path.join(r["dir"], "run.h5"))]


def fig1_snapshot(study, out):
    runs = done_runs(study)
    if not runs:
        return
    with h5py.File(os.path.join(runs[0]["dir"], "run.h5"), "r") as f:
        pos = f["particles/all/position/value"][-1]
        rad = f["particles/all/radius"][()]
        L = float(f["particles/all/box/edges"][0])
        off = f["connectivity/bridges/offset"][()]
        br = f["connectivity/bridges/value"][off[-2]:off[-1]]
    base = os.path.join(out, f"{study['file_stem']}_fig1_snapshot")
    write_csv(base + ".csv", ["id", "x", "y", "radius"], [[i, *pos[i], rad[i]] for i in range(len(rad))])
    fig, ax = plt.subplots(figsize=(6, 6))
    for (x, y), r in zip(pos, rad):
        ax.add_patch(Circle((x, y), r, fc="#9ecae1" if r < 0.5 else "#3182bd", ec="k", lw=0.2))
    segs = []
    for a, b in br:
        d = pos[b] - pos[a]
        d -= L * (d / L).round()  # minimum image
        segs.append([pos[a], pos[a] + d])
    ax.add_collection(LineCollection(segs, colors="r", linewidths=0.6))
    ax.set_xlim(0, L)
    ax.set_ylim(0, L)
    ax.set_aspect("equal")
    ax.set_title(f"{study['name']}: last frame of {runs[0]['run_id'][:8]}, {len(br)} bridges")
    save(fig, base + ".png")


def fig2_profiles(study, out):
    """One profile per forcing step of the first run when it ramps; else the last step of each
    run (a fixed-force study such as fig2_profiles: one curve per F_e, as in the paper)."""
    runs = done_runs(study)
    if not runs:
        return
    curves = []  # (F_e, x, v_y, dv_y/dx)
    for r in runs[:8]:
        with h5py.File(os.path.join(r["dir"], "run.h5"), "r") as f:
            x = f["observables/profiles/x"][()]
            vy = f["observables/profiles/v_y"][()]
            g = f["observables/profiles/dvy_dx"][()]
            Fe = f["observables/steps/F_e"][()]
        if len(Fe) > 1 and r is runs[0] and len(runs) == 1:
            curves += [(Fe[k], x, vy[k], g[k]) for k in range(len(Fe))]
        else:
            curves.append((Fe[-1], x, vy[-1], g[-1]))
    curves.sort(key=lambda c: c[0])
    base = os.path.join(out, f"{study['file_stem']}_fig2_profiles")
    rows = [[c[0], c[1][i], c[2][i], c[3][i]] for c in curves for i in range(len(c[1]))]
    write_csv(base + ".csv", ["F_e", "x", "v_y", "dvy_dx"], rows)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax2 = ax.twinx()
    for Fe, x, vy, g in curves:
        line, = ax.plot(x, vy, "-", lw=1, label=f"F_e = {Fe:.4g}")
        ax2.plot(x, g, ":", lw=1, color=line.get_color())
    ax.set_xlabel("x")
    ax.set_ylabel("v_y(x) (solid)")
    ax2.set_ylabel("dv_y/dx (dotted)")
    if len(curves) <= 8:
        ax.legend(fontsize=7)
    save(fig, base + ".png")


def fig3_series(study, out):
    runs = done_runs(study)[:12]
    if not runs:
        return
    base = os.path.join(out, f"{study['file_stem']}_fig3_dvy_vs_t")
    rows = []
    fig, ax = plt.subplots(figsize=(7, 4))
    curves = []
    for r in runs:
        t, d, Fe = columns(r, "series", "t", "dvy", "F_e")
        curves.append((Fe[0], r, t, d, Fe))
    for _, r, t, d, Fe in sorted(curves, key=lambda c: c[0]):  # legend ordered by force
        rows += [[r["run_id"], t[i], Fe[i], d[i]] for i in range(len(t))]
        ax.plot(t, d, lw=0.8, label=f"{r['run_id'][:8]} F_e(0) = {Fe[0]:.4g}")
    write_csv(base + ".csv", ["run_id", "t", "F_e", "dvy"], rows)
    ax.set_xlabel("t")
    ax.set_ylabel("Delta v_y")
    ax.legend(fontsize=6)
    save(fig, base + ".png")


def fig45_loop(study, out):
    runs = done_runs(study)
    if not runs:
        return
    base = os.path.join(out, f"{study['file_stem']}_fig45_dvy_vs_Fe")
    rows = []
    fig, ax = plt.subplots(figsize=(6, 4))
    for r in runs:
        Fe, d, stage = columns(r, "steps", "F_e", "dvy", "stage")
        rows += [[r["run_id"], int(stage[k]), Fe[k], d[k]] for k in range(len(Fe))]
        for s in sorted(set(stage)):
            k = [i for i in range(len(Fe)) if stage[i] == s]
            ax.plot([Fe[i] for i in k], [d[i] for i in k], "+-" if s == 0 else "*-", lw=0.6)
    write_csv(base + ".csv", ["run_id", "stage", "F_e", "dvy"], rows)
    ax.set_xlabel("F_e")
    ax.set_ylabel("<Delta v_y> over the step's second half")
    save(fig, base + ".png")


def fs_with_interval(p):
    """F_s of a point and its 95 % interval [low, high]: the threshold model's where it has one,
    else the mean over runs with +-1.96 standard errors, else the mean alone (no bar)."""
    t = p.get("threshold_model") or {}
    if t.get("F_s") is not None:
        return t["F_s"], t["F_s_low"], t["F_s_high"], "model"
    se = p.get("Fs_se")
    if se is not None:
        return p["Fs_mean"], p["Fs_mean"] - 1.96 * se, p["Fs_mean"] + 1.96 * se, "mean"
    return p["Fs_mean"], p["Fs_mean"], p["Fs_mean"], "none"


def fig6_fs_against_T(study, pts, out):
    """F_s(T) L/(8 eps) against the trial length T per point: where the estimate still moves."""
    curves = [p for p in pts if len((p.get("threshold_model") or {}).get("by_T", [])) >= 2]
    if not curves:
        return
    base = os.path.join(out, f"{study['file_stem']}_fig6_Fs_of_T")
    rows = []
    fig, ax = plt.subplots(figsize=(6, 4))
    for p in sorted(curves, key=lambda q: (q["phi"], q["L"])):
        s = p["L"] / (8 * p["epsilon"])
        est = [e for e in p["threshold_model"]["by_T"] if e.get("F_s") is not None]
        Ts = [e["T"] for e in est]
        ys = [e["F_s"] * s for e in est]
        lo = [(e["F_s"] - e["F_s_low"]) * s for e in est]
        hi = [(e["F_s_high"] - e["F_s"]) * s for e in est]
        ax.errorbar(Ts, ys, yerr=[lo, hi], fmt="o-", ms=3, capsize=2,
                    label=f"$\\phi$ = {p['phi']:.2f}, L = {p['L']:g}")
        for e in est:
            rows.append([p["phi"], p["epsilon"], p["L"], e["T"], e["seeds"], e["trials"],
                         e["F_s"] * s, e["F_s_low"] * s, e["F_s_high"] * s])
    write_csv(base + ".csv", ["phi", "epsilon", "L", "T", "seeds", "trials", "Fs_L_over_8eps",
                              "low", "high"], rows)
    ax.set_xscale("log")
    ax.set_xlabel(r"trial length $T$ ($\tau$)")
    ax.set_ylabel(r"$F_s(T)\,L/(8\varepsilon)$, 95 % interval")
    ax.legend(fontsize=7)
    save(fig, base + ".png")


def fig678_dependence(study, out):
    pts = [p for p in study["points"] if p["n_Fs"] > 0]
    for key, name, xf, label in (("L", "fig6_vs_inverse_L", lambda p: 1 / p["L"], "1/L"),
                                 ("phi", "fig7_vs_phi", lambda p: p["phi"], "phi"),
                                 ("epsilon", "fig8_vs_eps", lambda p: p["epsilon"], "eps")):
        if len({p[key] for p in pts}) < 2:
            continue
        base = os.path.join(out, f"{study['file_stem']}_{name}")
        rows = []
        fig, ax = plt.subplots(figsize=(6, 4))
        for p in pts:
            s = p["L"] / (8 * p["epsilon"])
            fs, lo, hi, source = fs_with_interval(p)
            t = p.get("threshold_model") or {}
            rows.append([p["phi"], p["epsilon"], p["L"], p["n_Fs"], t.get("seeds", ""),
                         fs * s, lo * s, hi * s, source,
                         p.get("n_Ff", 0), p["Ff_mean"] * s if p.get("n_Ff", 0) else "",
                         p["Ff_se"] * s if p.get("n_Ff", 0) and p.get("Ff_se") is not None else ""])
            ax.errorbar(xf(p), fs * s, yerr=[[(fs - lo) * s], [(hi - fs) * s]], fmt="+k", capsize=2)
            if p.get("n_Ff", 0) > 0:
                ax.errorbar(xf(p), p["Ff_mean"] * s, yerr=(p.get("Ff_se") or 0) * s, fmt="*b")
        write_csv(base + ".csv", ["phi", "epsilon", "L", "n", "seeds", "Fs_L_over_8eps", "low",
                                  "high", "interval_from", "n_Ff", "Ff_L_over_8eps", "Ff_se"], rows)
        if key == "L":  # the paper's Fig. 6: F_s L / (8 eps) close to 2 and 5, independent of L
            xs = sorted({1 / p["L"] for p in pts} | {0.0})
            for phi, level, colour in ((0.70, 2.0, "g"), (0.82, 5.0, "m")):
                if any(abs(p["phi"] - phi) < 1e-9 for p in pts):
                    ax.plot(xs, [level] * len(xs), colour + "--", lw=0.8,
                            label=f"paper F_s L/(8 eps) ~ {level:g} (phi {phi:.2f})")
            ax.legend(fontsize=7)
            fig6_fs_against_T(study, pts, out)
        if key == "L" and any(p.get("n_Ff", 0) > 0 for p in pts):
            xs = sorted(1 / p["L"] for p in pts)
            ax.plot(xs, [1.9 + 60 * x for x in xs], "b:", lw=0.8, label="paper F_f fit 1.9 + 60/L (phi 0.7)")
            ax.legend(fontsize=7)
        ax.set_xlabel(label)
        ax.set_ylabel("F L / (8 eps)  (+ F_s, 95 % interval; * F_f)")
        save(fig, base + ".png")


def fig9_collapse(manifest, out):
    c = manifest.get("collapse")
    if not c or not c.get("points"):
        return
    base = os.path.join(out, "fig9_collapse")
    write_csv(base + ".csv", ["study", "phi", "epsilon", "L", "x", "y", "low", "high", "source"],
              [[p["study"], p["phi"], p["epsilon"], p["L"], p["x"], p["y"], p.get("y_low", p["y"]),
                p.get("y_high", p["y"]), p.get("source", "")] for p in c["points"]])
    fig, ax = plt.subplots(figsize=(5, 5))
    for p in c["points"]:
        lo, hi = p.get("y_low", p["y"]), p.get("y_high", p["y"])
        if hi <= lo and p.get("y_se") is not None:
            lo, hi = p["y"] - 1.96 * p["y_se"], p["y"] + 1.96 * p["y_se"]
        ax.errorbar(p["x"], p["y"], yerr=[[p["y"] - lo], [hi - p["y"]]], fmt="o", ms=3, capsize=2)
    xs = [0, max(p["x"] for p in c["points"]) * 1.1]
    fb = c["fit_B"]
    B = fb["B"]
    band = f" [{fb['B_low']:.3f}, {fb['B_high']:.3f}]" if "B_low" in fb else ""
    ax.plot(xs, [B * x for x in xs], "g--", label=f"B = {B:.3f}{band} (95 %, {fb.get('weighting', '')})")
    ax.plot(xs, [0.45 * x for x in xs], "k:", label="paper B = 0.45")
    ax.set_xlabel("-ln sqrt(2 eps) sqrt(phi / (phi_rcp - phi))")
    ax.set_ylabel("F_s L / (8 eps)")
    ax.legend()
    save(fig, base + ".png")


def figures_of(study):
    """The study's "figures" list, else what its measurement shows: fixed-force runs their
    snapshot, profiles and Delta v_y(t); ramps their profiles per step, Delta v_y(t) and the loop;
    bisections their trials' Delta v_y(t); branches their ramps up against F_e."""
    if "figures" in study:
        return study["figures"]
    return {"fixed": ["fig1", "fig2", "fig3"],
            "F_s": ["fig2", "fig3", "fig45"],
            "F_s_F_f": ["fig2", "fig3", "fig45"],
            "F_s_bisection": ["fig3"],
            "F_f_branches": ["fig45"]}.get(study["measurement"], [])


def main(manifest_path, out):
    manifest = json.load(open(manifest_path))
    os.makedirs(out, exist_ok=True)
    for study in manifest["studies"]:
        for name in figures_of(study):
            if name == "fig1":
                fig1_snapshot(study, out)
            elif name == "fig2":
                fig2_profiles(study, out)
            elif name == "fig3":
                fig3_series(study, out)
            elif name == "fig45":
                fig45_loop(study, out)
        fig678_dependence(study, out)  # draws only what the study varies
    fig9_collapse(manifest, out)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
