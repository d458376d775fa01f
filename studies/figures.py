#!/usr/bin/env python3
"""The paper's figures from a wetsweep manifest (written by `wetsweep plot`): each figure as a
PNG and an SVG plus the CSV of exactly what it shows. Reads run.h5 files with h5py (H5MD
layout) and the state points and collapse fit from the manifest. Prints the path of every file
it writes (`wetsweep plot` and `wetsweep report` read those lines).

Figures (after Rahbari et al., PRE 82, 061305), per study those its "figures" list names, or by
default those its measurement shows (see figures_of):
  fig1  snapshot of disks and bridges (last frame of one finished run)
  fig2  v_y(x) and dv_y/dx of a few forcing steps of one run (fixed force: one run per F_e)
  fig3  Delta v_y against time, one panel per state point, one curve per seed (or F_e)
  fig45 Delta v_y per forcing step against F_e: the hysteresis loop, ramp down and up
  fig6  F L/(8 eps) against 1/L           (when the study varies L)
  fig7  F L/(8 eps) against phi, with Eq. (15) at the study's eps   (when it varies phi)
  fig8  F L/(8 eps) against eps, with Eq. (15) at the study's phi   (when it varies eps)
  phase_diagram  F_e against phi: arrested, hysteresis and fluid regions (when F_s spans phi)
  fig9  the collapse of Eq. (15) with the fitted B and the paper's B = 0.45
        (<stems>_fig9_collapse: the stems of the studies it pools, joined by +)
Units are the simulation's: F_c, tau, R_s + R_l (docs/running_one_simulation.md).
"""
import csv
import functools
import json
import math
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Circle, Patch  # noqa: E402

# Eq. (15): F_s L/(8 eps) = B (-ln sqrt(2 eps)) sqrt(phi/(phi_rcp - phi)), the paper's values.
B_PAPER = 0.45
PHI_RCP = 0.84

# One place for every symbol and unit (mathtext): the quantity's key -> (symbol, unit or None).
QUANTITY = {
    "F_e": (r"$F_e$", r"$F_c$"),
    "t": (r"$t$", r"$\tau$"),
    "T": (r"trial length $T$", r"$\tau$"),
    "x": (r"$x$", r"$R_s+R_l$"),
    "y": (r"$y$", r"$R_s+R_l$"),
    "dvy": (r"$\Delta v_y$", r"$(R_s+R_l)/\tau$"),
    "dvy_step": (r"$\langle\Delta v_y\rangle$ over the step's second half", r"$(R_s+R_l)/\tau$"),
    "v_y": (r"$v_y(x)$", r"$(R_s+R_l)/\tau$"),
    "dvy_dx": (r"$\dot\gamma=\partial_x v_y$", r"$1/\tau$"),
    "phi": (r"$\phi$", None),
    "epsilon": (r"$\varepsilon$", r"$F_c\,(R_s+R_l)$"),  # rupture energy F_c s_c
    "L": (r"$L$", r"$R_s+R_l$"),
    "inv_L": (r"$1/L$", r"$1/(R_s+R_l)$"),
    "seed": ("seed", None),
    "F_scaled": (r"$F\,L/(8\varepsilon)$", None),
    "Fs_scaled": (r"$F_s L/(8\varepsilon)$", None),
    "Fs_T_scaled": (r"$F_s(T)\,L/(8\varepsilon)$", None),
    "x15": (r"$x=-\ln\sqrt{2\varepsilon}\;\sqrt{\phi/(\phi_{\mathrm{rcp}}-\phi)}$", None),
}
# What names a run in a legend or title: its state point, seed and (fixed-force) F_e.
RUN_KEYS = ("phi", "epsilon", "L", "F_e", "seed")
POINT_KEYS = ("phi", "epsilon", "L")
# Where an interval drawn as a bar comes from, as the CSVs say it.
INTERVAL_FROM = {"model": "threshold model 95 % interval",
                 "hull": "none: the hull of the seeds' brackets (threshold model fallback)",
                 "mean": "mean -+ t_{n-1} standard errors over runs (95 %)",
                 "none": "none (one value, no interval)"}
FS_MARK, FF_MARK = "o", "*"  # F_s and F_f in every figure (the paper's + and *)

plt.rcParams.update({
    "font.size": 11, "axes.labelsize": 12, "axes.titlesize": 11, "legend.fontsize": 9.5,
    "xtick.labelsize": 10, "ytick.labelsize": 10, "lines.linewidth": 1.4,
    "savefig.dpi": 150, "figure.dpi": 100,
    "svg.hashsalt": "wetgranular",  # SVG ids reproducible from one drawing to the next
    "svg.fonttype": "none",  # text stays text in the SVG: editable, searchable, smaller
})


# --- labels ------------------------------------------------------------------------------------

def axis_label(q):
    sym, unit = QUANTITY[q]
    return f"{sym} ({unit})" if unit else sym


def value_text(q, v):
    """'$\\phi$ = 0.72', 'seed 2': how a legend or title names one value."""
    if q == "seed":
        return f"seed {int(v)}"
    return f"{QUANTITY[q][0]} = {v:.4g}"


def fields_text(fields, keys):
    return ", ".join(value_text(k, fields[k]) for k in keys if fields.get(k) is not None)


# --- output ------------------------------------------------------------------------------------

def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    print(path)


def save(fig, base):
    """base.png and base.svg (the talk's vector copy), both named on stdout."""
    fig.tight_layout()
    for ext in (".png", ".svg"):
        # "tight" keeps a legend placed beside the axes inside the file
        fig.savefig(base + ext, bbox_inches="tight", pad_inches=0.1,
                    metadata={"Date": None} if ext == ".svg" else None)
        print(base + ext)
    plt.close(fig)


# What each figure draws where it does not draw every finished run: its file stem -> the rule
# (its CSV still holds every run). main() writes it into the output folder's manifest.json
# ("figures_shown"); each is also said on stderr and on the figure.
SHOWN = {}


def note_shown(base, text):
    SHOWN[os.path.basename(base)] = text
    print(f"figures.py: {os.path.basename(base)}: {text}", file=sys.stderr)


def blank(v):
    return "" if v is None else v


# --- runs --------------------------------------------------------------------------------------

def h5(run):
    return h5py.File(os.path.join(run["dir"], "run.h5"), "r")


def columns(run, group, *names):
    """The named datasets of observables/<group> of a run's run.h5."""
    with h5(run) as f:
        return [f[f"observables/{group}/{n}"][()] for n in names]


def done_runs(study):
    """Finished runs whose files verified (a withheld run is left out of every figure)."""
    return [r for r in study["runs"] if r["state"] == "done" and not r.get("withheld")
            and os.path.exists(os.path.join(r["dir"], "run.h5"))]


def run_fields(run):
    """phi, epsilon, L, seed from the manifest's run (else its point); F_e from its point, else,
    for a run at one fixed force (a bisection's trial), from its run.h5."""
    pt = run.get("point") or {}
    f = {k: run.get(k, pt.get(f"model.{k}")) for k in POINT_KEYS}
    f["seed"] = run.get("seed", pt.get("preparation.seed"))
    f["F_e"] = pt.get("forcing.F_e", fixed_force(run["dir"]))
    return f


@functools.lru_cache(maxsize=None)
def fixed_force(run_dir):
    """The F_e of a run whose every step is one fixed force (kind 0), else None."""
    try:
        with h5py.File(os.path.join(run_dir, "run.h5"), "r") as f:
            Fe, kind = f["observables/steps/F_e"][()], f["observables/steps/kind"][()]
    except (OSError, KeyError):
        return None
    return float(Fe[0]) if len(Fe) and (kind == 0).all() and (Fe == Fe[0]).all() else None


def varying(fields_list, keys=RUN_KEYS):
    return [k for k in keys if len({f.get(k) for f in fields_list if f.get(k) is not None}) > 1]


def constant(fields_list, keys=RUN_KEYS):
    vary = varying(fields_list, keys)
    return [k for k in keys if k not in vary and fields_list and fields_list[0].get(k) is not None]


def sort_key(fields):
    return tuple(-math.inf if fields.get(k) is None else fields[k] for k in ("F_e", "phi", "epsilon", "L", "seed"))


def study_title(study, fields_list, keys=RUN_KEYS):
    """The study's name and what all its runs share (what varies goes into legends)."""
    common = fields_text(fields_list[0], constant(fields_list, keys)) if fields_list else ""
    return f"{study['name']}: {common}" if common else study["name"]


def colours(n, ordered):
    """n colours: a sequential map where the values are ordered (F_e), else distinct ones."""
    if ordered and n > 1:
        cmap = plt.get_cmap("viridis")
        return [cmap(0.9 * i / (n - 1)) for i in range(n)]
    cmap = plt.get_cmap("tab10")
    return [cmap(i % 10) for i in range(n)]


class CurveStyle:
    """One encoding for the per-run curves of figs. 3 and 4-5: a panel per state point (phi,
    eps, L, what varies of them), within it a colour per F_e where the study varies it, else
    per seed; with F_e in colour the seeds (up to 4) take line styles."""
    DASHES = ("-", "--", ":", "-.")

    def __init__(self, fields_list):
        vary = varying(fields_list)
        self.panel_keys = [k for k in POINT_KEYS if k in vary]
        self.colour_key = "F_e" if "F_e" in vary else ("seed" if "seed" in vary else None)
        self.seeds = sorted({f["seed"] for f in fields_list if f.get("seed") is not None})
        self.dash_by_seed = self.colour_key == "F_e" and 1 < len(self.seeds) <= len(self.DASHES)
        values = sorted({f[self.colour_key] for f in fields_list}) if self.colour_key else [None]
        self.colour_of = dict(zip(values, colours(len(values), self.colour_key == "F_e")))

    def panel(self, fields):
        return tuple(fields[k] for k in self.panel_keys)

    def panel_title(self, fields):
        return fields_text(fields, self.panel_keys)

    def colour(self, fields):
        return self.colour_of[fields[self.colour_key] if self.colour_key else None]

    def dash(self, fields):
        return self.DASHES[self.seeds.index(fields["seed"])] if self.dash_by_seed else "-"

    def handles(self, marker=None):
        """Legend entries for the colours and, where used, the seeds' line styles."""
        out = []
        if self.colour_key:
            out += [(Line2D([], [], color=c, marker=marker), value_text(self.colour_key, v))
                    for v, c in self.colour_of.items()]
        if self.dash_by_seed:
            out += [(Line2D([], [], color="0.3", ls=d), value_text("seed", s))
                    for s, d in zip(self.seeds, self.DASHES)]
        elif self.colour_key == "F_e" and len(self.seeds) > 1:
            out.append((Line2D([], [], color="none"), f"seeds {self.seeds[0]}-{self.seeds[-1]}, one curve each"))
        return out


def panel_grid(n, width=4.6, height=3.5, max_cols=3):
    """n panels in rows of at most max_cols: the figure and a flat list of its axes."""
    cols = 2 if n == 4 else min(n, max_cols)  # 2 x 2 rather than 3 + 1
    rows = math.ceil(n / cols)
    if n == 1:
        width, height = 6.4, 4.3
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False)
    flat = list(axes.flat)
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def by_panel(style, runs, fields):
    """Runs grouped by panel, panels and the runs in them in a fixed order."""
    groups = {}
    for r, f in sorted(zip(runs, fields), key=lambda rf: sort_key(rf[1])):
        groups.setdefault(style.panel(f), []).append((r, f))
    return [groups[k] for k in sorted(groups)]


def figure_legend(fig, axes, handles, title=None):
    """One legend for all panels: inside a single panel, else beside the grid."""
    if not handles:
        return
    h, labels = zip(*handles)
    if len(axes) == 1 and len(handles) <= 6:
        axes[0].legend(h, labels, title=title, loc="best", framealpha=0.9)
    else:
        fig.legend(h, labels, title=title, loc="center left", bbox_to_anchor=(1.0, 0.5), frameon=False)


# --- fig1, fig2, fig3, fig45: per run --------------------------------------------------------

def fig1_snapshot(study, out):
    runs = done_runs(study)
    if not runs:
        return
    run = min(runs, key=lambda r: sort_key(run_fields(r)))  # the smallest force, as the paper's
    with h5(run) as f:
        pos = f["particles/all/position/value"][-1]
        t = float(f["particles/all/position/time"][-1])
        rad = f["particles/all/radius"][()]
        L = float(f["particles/all/box/edges"][0])
        off = f["connectivity/bridges/offset"][()]
        br = f["connectivity/bridges/value"][off[-2]:off[-1]]
        Fe = float(f["observables/steps/F_e"][-1])
    base = os.path.join(out, f"{study['file_stem']}_fig1_snapshot")
    write_csv(base + ".csv", ["id", "x", "y", "radius"], [[i, *pos[i], rad[i]] for i in range(len(rad))])
    fig, ax = plt.subplots(figsize=(6.2, 6.6))
    small, large = "#9ecae1", "#3182bd"
    for (x, y), r in zip(pos, rad):
        ax.add_patch(Circle((x, y), r, fc=small if r < 0.5 else large, ec="k", lw=0.2))
    segs = []
    for a, b in br:
        d = pos[b] - pos[a]
        d -= L * (d / L).round()  # minimum image
        segs.append([pos[a], pos[a] + d])
    ax.add_collection(LineCollection(segs, colors="r", linewidths=0.8))
    ax.set_xlim(0, L)
    ax.set_ylim(0, L)
    ax.set_aspect("equal")
    ax.set_xlabel(axis_label("x"))
    ax.set_ylabel(axis_label("y"))
    fields = run_fields(run)
    ax.set_title(f"{study['name']}: {fields_text(fields, ('phi', 'epsilon', 'L', 'seed'))}\n"
                 f"{value_text('F_e', Fe)}, last frame $t$ = {t:g} $\\tau$")
    ax.legend([Patch(fc=small, ec="k"), Patch(fc=large, ec="k"), Line2D([], [], color="r")],
              [r"small disk $R_s$", r"large disk $R_l$", f"capillary bridge ({len(br)})"],
              loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=3, frameon=False)
    save(fig, base)


def profile_steps(study, runs):
    """The profiles fig2 shows, as (run, step index): a ramp's steps of one run (its first stage,
    at most six spread over it, the first arrested step kept: the transition, as the paper's
    lower curve), or for fixed-force runs (one step each) one run per F_e, of the first state
    point and seed."""
    ordered = sorted(runs, key=lambda r: sort_key(run_fields(r)))

    def first_stage(r):  # the steps of the run's first stage, no quench, and their verdicts
        Fe, stage, kind, arrested = columns(r, "steps", "F_e", "stage", "kind", "arrested")
        ks = [k for k in range(len(Fe)) if stage[k] == stage[0] and kind[k] != 3]
        return ks, [k for k in ks if arrested[k] == 1]

    if len(columns(ordered[0], "steps", "F_e")[0]) > 1:
        stages = [(r, *first_stage(r)) for r in ordered]
        run, ks, arrested = next((s for s in stages if s[2]), stages[0])
        if len(ks) > 6:
            keep = {ks[round(i * (len(ks) - 1) / 4)] for i in range(5)} | set(arrested[:1])
            ks = sorted(keep)
        return [(run, k) for k in ks]
    f0 = run_fields(ordered[0])
    same = [r for r in ordered if all(run_fields(r)[k] == f0[k] for k in ("phi", "epsilon", "L", "seed"))]
    return [(r, -1) for r in same[:8]]


def com_drift(f, k):
    """The centre of mass's v_y over step k's second half (the window its profile averages),
    from the series: a packing that arrests as a whole can drift, and its profile then sits at
    that drift, not at 0."""
    t0, t1 = f["observables/steps/t_start"][k], f["observables/steps/t_end"][k]
    t, v = f["observables/series/t"][()], f["observables/series/v_com_y"][()]
    inside = (t >= 0.5 * (t0 + t1)) & (t <= t1)
    return float(v[inside].mean()) if inside.any() else 0.0


def fig2_profiles(study, out):
    """As the paper's Fig. 2: v_y(x) in the centre-of-mass frame and the shear rate of steady
    states at a few F_e (here stacked, one panel each, rather than on two y axes), coloured by
    F_e."""
    runs = done_runs(study)
    if not runs:
        return
    curves = []  # (F_e, arrested, x, v_y - v_com_y, dv_y/dx, run, step)
    for r, k in profile_steps(study, runs):
        with h5(r) as f:
            k = k if k >= 0 else len(f["observables/steps/F_e"]) - 1
            x = f["observables/profiles/x"][()]
            vy = f["observables/profiles/v_y"][k] - com_drift(f, k)
            g = f["observables/profiles/dvy_dx"][k]
            Fe = float(f["observables/steps/F_e"][k])
            arrested = int(f["observables/steps/arrested"][k])
        curves.append((Fe, arrested, x, vy, g, r, k))
    curves.sort(key=lambda c: c[0])
    base = os.path.join(out, f"{study['file_stem']}_fig2_profiles")
    drawn = {(c[5]["run_id"], c[6]) for c in curves}
    rows, steps = [], 0  # every step of every finished run, marked where drawn
    for r in runs:
        fl = run_fields(r)
        with h5(r) as f:
            x = f["observables/profiles/x"][()]
            vys, gs = f["observables/profiles/v_y"][()], f["observables/profiles/dvy_dx"][()]
            Fes, verdicts = f["observables/steps/F_e"][()], f["observables/steps/arrested"][()]
            drifts = [com_drift(f, k) for k in range(len(vys))]
        for k in range(len(vys)):
            steps += 1
            rows += [[r["run_id"], fl["phi"], fl["epsilon"], fl["L"], fl["seed"], k, Fes[k],
                      verdicts[k], int((r["run_id"], k) in drawn), x[i], vys[k][i],
                      vys[k][i] - drifts[k], gs[k][i]] for i in range(len(x))]
    write_csv(base + ".csv", ["run_id", "phi", "epsilon", "L", "seed", "step", "F_e", "arrested",
                              "drawn", "x", "v_y", "v_y_com_frame", "dvy_dx"], rows)
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True)
    palette = colours(len(curves), ordered=True)
    verdict = {1: " (arrested)", -1: " (undetermined)"}
    for (Fe, arrested, x, vy, g, r, k), c in zip(curves, palette):
        ax.plot(x, vy, "o-", ms=3.5, color=c, label=value_text("F_e", Fe) + verdict.get(arrested, ""))
        ax2.plot(x, g, "o-", ms=3.5, color=c)
    for a in (ax, ax2):
        a.axhline(0, color="0.6", lw=0.8, ls=":")
    ax.set_ylabel(axis_label("v_y") + "\n(centre-of-mass frame)")
    ax2.set_ylabel(axis_label("dvy_dx"))
    ax2.set_xlabel(axis_label("x"))
    fl = run_fields(curves[0][5])
    shown = ("phi", "epsilon", "L", "seed")
    what = "steps of one ramp" if len({c[5]["run_id"] for c in curves}) == 1 else "one run per force"
    ax.set_title(f"{study['name']}: {fields_text(fl, shown)}\n{what}, each averaged over its second half")
    if len(curves) < steps:
        rule = ("the first stage of the first ramp that arrests, at most six of its steps with the "
                "first arrested one" if what == "steps of one ramp" else
                "one run per F_e, of the first state point and seed")
        note_shown(base, f"{len(curves)} of {steps} profiles drawn ({len(runs)} runs): {rule} "
                         f"(the CSV holds all {steps})")
        ax2.set_title(f"{len(curves)} of {steps} profiles drawn; all in the CSV", fontsize=8)
    fig.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), frameon=False)
    save(fig, base)


FIG3_CURVES = 24  # more curves than this make Fig. 3's panels unreadable


def fig3_selection(runs):
    """The runs Fig. 3 draws, and the rule when it is not all of them: beyond FIG3_CURVES, per
    seed of each state point its bracket (the trial at the highest F_e that arrested and the one
    at the lowest that flowed: the two nearest its threshold), then, if that is still too many,
    an even spread over those in the order of phi, eps, L, seed, F_e."""
    if len(runs) <= FIG3_CURVES:
        return runs, None
    chains = {}
    for r in runs:
        f = run_fields(r)
        chains.setdefault(tuple(f[k] for k in ("phi", "epsilon", "L", "seed")), []).append((r, f))
    kept, rule = [], "per seed, its highest arrested and lowest fluid F_e"
    for members in chains.values():
        arrested = [m for m in members if m[0].get("outcome") == "arrested"]
        fluid = [m for m in members if m[0].get("outcome") == "fluid"]
        pick = []
        if arrested:
            pick.append(max(arrested, key=lambda m: -math.inf if m[1]["F_e"] is None else m[1]["F_e"]))
        if fluid:
            pick.append(min(fluid, key=lambda m: math.inf if m[1]["F_e"] is None else m[1]["F_e"]))
        kept += [m[0] for m in (pick or members[-1:])]
    kept.sort(key=lambda r: sort_key(run_fields(r))[1:] + sort_key(run_fields(r))[:1])
    if len(kept) > FIG3_CURVES:
        kept = [kept[round(i * (len(kept) - 1) / (FIG3_CURVES - 1))] for i in range(FIG3_CURVES)]
        rule += f", then {FIG3_CURVES} spread evenly over them"
    return kept, f"{len(kept)} of {len(runs)} runs drawn: {rule} (the CSV holds all {len(runs)})"


def fig3_series(study, out):
    """Delta v_y(t) per run (the paper's Figs. 3 and 4); for a ramp the force F_e(t) on the
    right axis, as Fig. 4's thin line. The CSV holds every finished run; the figure at most
    FIG3_CURVES of them (fig3_selection), and says so."""
    every = done_runs(study)
    if not every:
        return
    runs, shown = fig3_selection(every)
    drawn = {r["run_id"] for r in runs}
    base = os.path.join(out, f"{study['file_stem']}_fig3_dvy_vs_t")
    rows = []
    for r in every:
        f = run_fields(r)
        t, d, Fe = columns(r, "series", "t", "dvy", "F_e")
        rows += [[r["run_id"], f["phi"], f["epsilon"], f["L"], f["seed"], int(r["run_id"] in drawn),
                  t[j], Fe[j], d[j]] for j in range(len(t))]
    fields = [run_fields(r) for r in runs]
    style = CurveStyle(fields)
    panels = by_panel(style, runs, fields)
    fig, axes = panel_grid(len(panels))
    for i, (ax, members) in enumerate(zip(axes, panels)):
        force = None  # the longest changing F_e(t) of the panel
        for r, f in members:
            t, d, Fe = columns(r, "series", "t", "dvy", "F_e")
            ax.plot(t, d, lw=1.0, color=style.colour(f), ls=style.dash(f))
            if Fe.min() != Fe.max() and (force is None or len(t) > len(force[0])):
                force = (t, Fe)
        ax.axhline(0, color="0.5", lw=0.8, ls=":")
        ax.set_xlabel(axis_label("t"))
        ax.set_ylabel(axis_label("dvy"))
        if style.panel_keys:
            ax.set_title(style.panel_title(members[0][1]))
        if force is not None:
            axf = ax.twinx()
            axf.plot(*force, color="g", lw=0.8, alpha=0.7)
            axf.set_ylim(bottom=0)
            if i % 3 == 2 or i == len(panels) - 1:  # the right-hand column only
                axf.set_ylabel(axis_label("F_e") + " (green)", color="g")
            axf.tick_params(axis="y", colors="g")
    write_csv(base + ".csv", ["run_id", "phi", "epsilon", "L", "seed", "drawn", "t", "F_e", "dvy"],
              rows)
    fig.suptitle(study_title(study, fields) + (f"\n{shown}" if shown else ""))
    if shown:
        note_shown(base, shown)
    figure_legend(fig, axes, style.handles())
    save(fig, base)


def stage_direction(Fe):
    """'down' or 'up' by where a stage's force goes; a single step (a hold) by its level."""
    if len(Fe) > 1 and Fe[-1] != Fe[0]:
        return "down" if Fe[-1] < Fe[0] else "up"
    return "hold"


DIRECTION_STYLE = {"down": dict(ls="-", marker="v"), "up": dict(ls="--", marker="^", mfc="none"),
                   "hold": dict(ls="", marker="s")}


def fig45_loop(study, out):
    """The paper's Fig. 5: <Delta v_y> per forcing step against F_e; ramp down solid with
    down-pointing triangles, ramp up dashed with open up-pointing ones."""
    runs = done_runs(study)
    if not runs:
        return
    fields = [run_fields(r) for r in runs]
    style = CurveStyle(fields)
    panels = by_panel(style, runs, fields)
    base = os.path.join(out, f"{study['file_stem']}_fig45_dvy_vs_Fe")
    rows = []
    seen = set()
    fig, axes = panel_grid(len(panels))
    for ax, members in zip(axes, panels):
        for r, f in members:
            Fe, d, stage, kind = columns(r, "steps", "F_e", "dvy", "stage", "kind")
            for s in sorted(set(stage)):
                k = [i for i in range(len(Fe)) if stage[i] == s and kind[i] != 3]  # no quench
                if not k:
                    continue
                way = stage_direction([Fe[i] for i in k])
                seen.add(way)
                rows += [[r["run_id"], f["phi"], f["epsilon"], f["L"], f["seed"], int(s), way,
                          Fe[i], d[i]] for i in k]
                ax.plot([Fe[i] for i in k], [d[i] for i in k], color=style.colour(f), ms=5,
                        lw=1.1, **DIRECTION_STYLE[way])
        ax.axhline(0, color="0.5", lw=0.8, ls=":")
        ax.set_xlabel(axis_label("F_e"))
        ax.set_ylabel(axis_label("dvy") if len(panels) > 1 else axis_label("dvy_step"))
        if style.panel_keys:
            ax.set_title(style.panel_title(members[0][1]))
    write_csv(base + ".csv", ["run_id", "phi", "epsilon", "L", "seed", "stage", "direction",
                              "F_e", "dvy"], rows)
    title = study_title(study, fields)
    fig.suptitle(title + ("\nper step, mean over its second half" if len(panels) > 1 else ""))
    ways = {"down": "ramp down", "up": "ramp up", "hold": "single step"}
    handles = style.handles() + [(Line2D([], [], color="0.3", **DIRECTION_STYLE[w]), ways[w])
                                 for w in ("down", "up", "hold") if w in seen]
    figure_legend(fig, axes, handles)
    save(fig, base)


# --- F_s, F_f with their intervals -----------------------------------------------------------

def fs_with_interval(p):
    """F_s of a point and its 95 % interval [low, high]: the threshold model's where it has one,
    else the mean over runs with its 95 % interval (mean -+ t_{n-1} se), else the mean alone (no
    bar). A bound the data leave open is None."""
    t = p.get("threshold_model") or {}
    if t.get("F_s") is not None:
        # A fallback's range is the hull of its seeds' brackets, drawn as such (open marker,
        # dotted bar), never as a 95 % interval.
        kind = "model" if t.get("statistical", False) else "hull"
        return t["F_s"], t.get("F_s_low"), t.get("F_s_high"), kind
    if p.get("Fs_mean_low") is not None:
        return p["Fs_mean"], p["Fs_mean_low"], p["Fs_mean_high"], "mean"
    return p["Fs_mean"], p["Fs_mean"], p["Fs_mean"], "none"


def ff_with_interval(p):
    """F_f of a point with its 95 % interval: the threshold model's over the ramps' F_f
    brackets (one packing's branches one seed) where it has one, its bracket hull (kind
    "hull": drawn dotted, not a 95 % interval) where it falls back, else the mean over runs
    with mean -+ t_{n-1} se (a store of before)."""
    if not p.get("n_Ff"):
        return None
    m = p.get("fluidization_model") or {}
    if m.get("F_f") is not None:
        kind = "model" if m.get("statistical", False) else "hull"
        return m["F_f"], m.get("F_f_low"), m.get("F_f_high"), kind
    if p.get("Ff_low") is not None:
        return p["Ff_mean"], p["Ff_low"], p["Ff_high"], "mean"
    return p["Ff_mean"], p["Ff_mean"], p["Ff_mean"], "none"


def has_fs(p):
    return p.get("n_Fs", 0) > 0


def bar(ax, x, value, low, high, scale=1.0, dotted=False, **kw):
    """A point with its interval bar (none where the interval is a single value; an open bound
    draws no bar on that side); dotted: a range that is not a statistical interval."""
    lo = 0.0 if low is None else (value - low) * scale
    hi = 0.0 if high is None else (high - value) * scale
    yerr = [[lo], [hi]] if lo > 0 or hi > 0 else None
    drawn = ax.errorbar([x], [value * scale], yerr=yerr, capsize=3, elinewidth=1.0, ls="none", **kw)
    if dotted and yerr is not None:
        for line in drawn[2]:
            line.set_linestyle(":")


def scaled(v, s):
    return "" if v is None else v * s


def eq15_scaled(phi, eps, B=B_PAPER):
    """Eq. (15)'s F_s L/(8 eps)."""
    return B * -math.log(math.sqrt(2 * eps)) * math.sqrt(phi / (PHI_RCP - phi))


def interval_handles(any_ff):
    h = [(Line2D([], [], color="0.2", marker=FS_MARK, ls="none"), r"$F_s$, 95 % interval")]
    if any_ff:
        h.append((Line2D([], [], color="0.2", marker=FF_MARK, ms=9, ls="none"),
                  r"$F_f$, 95 % interval"))
    return h


# --- fig6, fig7, fig8: F L/(8 eps) against what the study varies ------------------------------

def fig6_fs_against_T(study, pts, out):
    """F_s(T) L/(8 eps) against the trial length T per point: where the estimate still moves."""
    curves = [p for p in pts if len((p.get("threshold_model") or {}).get("by_T", [])) >= 2]
    if not curves:
        return
    base = os.path.join(out, f"{study['file_stem']}_fig6_Fs_of_T")
    rows = []
    fig, ax = plt.subplots(figsize=(6.4, 4.3))
    for p in sorted(curves, key=lambda q: (q["phi"], q["L"])):
        s = p["L"] / (8 * p["epsilon"])
        est = [e for e in p["threshold_model"]["by_T"] if e.get("F_s") is not None]
        Ts = [e["T"] for e in est]
        ys = [e["F_s"] * s for e in est]
        stat = [e.get("statistical", True) for e in est]
        lo = [0 if e.get("F_s_low") is None or not ok else (e["F_s"] - e["F_s_low"]) * s
              for e, ok in zip(est, stat)]
        hi = [0 if e.get("F_s_high") is None or not ok else (e["F_s_high"] - e["F_s"]) * s
              for e, ok in zip(est, stat)]
        drawn = ax.errorbar(Ts, ys, yerr=[lo, hi], fmt="o-", ms=4, capsize=3,
                            label=fields_text(p, ("phi", "epsilon", "L")))
        # A T whose estimate fell back: an open marker and the seeds' bracket hull dotted, no
        # 95 % bar.
        for e in (e for e, ok in zip(est, stat) if not ok):
            colour = drawn[0].get_color()
            ax.plot([e["T"]], [e["F_s"] * s], "o", ms=6, mfc="white", color=colour, zorder=3)
            if e.get("F_s_low") is not None and e.get("F_s_high") is not None:
                ax.plot([e["T"]] * 2, [e["F_s_low"] * s, e["F_s_high"] * s], ls=":", color=colour)
        for e in est:
            rows.append([p["phi"], p["epsilon"], p["L"], e["T"], e["seeds"], e["trials"],
                         e["F_s"] * s, scaled(e.get("F_s_low"), s), scaled(e.get("F_s_high"), s),
                         "95 %" if e.get("statistical", True) else "hull (no interval)"])
    write_csv(base + ".csv", ["phi", "epsilon", "L", "T", "seeds", "trials", "Fs_L_over_8eps",
                              "low", "high", "interval"], rows)
    ax.set_xscale("log")
    ax.set_xlabel(axis_label("T"))
    ax.set_ylabel(axis_label("Fs_T_scaled") + ", 95 % interval\n(open, dotted: bracket hull, none)")
    ax.set_title(study["name"])
    ax.legend(loc="best")
    save(fig, base)


# key varied -> (file name, x quantity, x of a point)
DEPENDENCES = (("L", "fig6_vs_inverse_L", "inv_L", lambda p: 1 / p["L"]),
               ("phi", "fig7_vs_phi", "phi", lambda p: p["phi"]),
               ("epsilon", "fig8_vs_eps", "epsilon", lambda p: p["epsilon"]))


def point_groups(pts, key):
    """Points grouped by the state-point fields other than key that vary: (fields, points)."""
    others = [k for k in varying(pts, POINT_KEYS) if k != key]
    groups = {}
    for p in sorted(pts, key=lambda q: (q["phi"], q["epsilon"], q["L"])):
        groups.setdefault(tuple(p[k] for k in others), []).append(p)
    return others, [(dict(zip(others, k)), v) for k, v in sorted(groups.items())]


def dependence_rows(p):
    s = p["L"] / (8 * p["epsilon"])
    t = p.get("threshold_model") or {}
    row = [p["phi"], p["epsilon"], p["L"], p.get("n_Fs", 0), t.get("seeds", "")]
    if has_fs(p):
        fs, lo, hi, src = fs_with_interval(p)
        row += [fs * s, scaled(lo, s), scaled(hi, s), INTERVAL_FROM[src]]
    else:
        row += ["", "", "", ""]
    ff = ff_with_interval(p)
    row += [p.get("n_Ff", 0)]
    row += [ff[0] * s, scaled(ff[1], s), scaled(ff[2], s), INTERVAL_FROM[ff[3]]] if ff else ["", "", "", ""]
    row += [blank(p.get("Ff_se") and p["Ff_se"] * s), eq15_scaled(p["phi"], p["epsilon"])]
    return row


DEPENDENCE_HEADER = ["phi", "epsilon", "L", "n", "seeds", "Fs_L_over_8eps", "low", "high",
                     "interval_from", "n_Ff", "Ff_L_over_8eps", "Ff_low", "Ff_high",
                     "Ff_interval_from", "Ff_se", "eq15_L_over_8eps_B045"]


def draw_eq15(ax, key, xs_data, group_pts, colour):
    """Eq. (15) with B = 0.45 over the data's range at the group's other fields: fig7 at its eps,
    fig8 at its phi (it does not depend on L)."""
    p0 = group_pts[0]
    lo, hi = min(xs_data), max(xs_data)
    n = 60
    if key == "phi":
        top = min(hi + 0.02, PHI_RCP - 0.01)  # it diverges at phi_rcp
        xs = [lo - 0.02 + (top - lo + 0.02) * i / n for i in range(n + 1)]
        ys = [eq15_scaled(x, p0["epsilon"]) for x in xs]
    else:
        xs = [lo * 0.8 * (hi * 1.25 / (lo * 0.8)) ** (i / n) for i in range(n + 1)]
        xs = [x for x in xs if x < 0.5]  # -ln sqrt(2 eps) changes sign at eps = 1/2
        ys = [eq15_scaled(p0["phi"], x) for x in xs]
    ax.plot(xs, ys, ls="--", color=colour, lw=1.2)


def fig678_dependence(study, out):
    pts = [p for p in study["points"] if has_fs(p) or p.get("n_Ff", 0) > 0]
    for key, name, xq, xf in DEPENDENCES:
        if len({p[key] for p in pts if has_fs(p)}) < 2:
            continue
        base = os.path.join(out, f"{study['file_stem']}_{name}")
        others, groups = point_groups(pts, key)
        palette = colours(len(groups), ordered=False)
        fig, ax = plt.subplots(figsize=(6.8, 4.6))
        handles = []
        for (gf, gp), c in zip(groups, palette):
            for p in gp:
                s = p["L"] / (8 * p["epsilon"])
                if has_fs(p):
                    fs = fs_with_interval(p)
                    hull = fs[3] == "hull"
                    bar(ax, xf(p), *fs[:3], scale=s, marker=FS_MARK, ms=6, color=c,
                        mfc="white" if hull else c, dotted=hull)
                ff = ff_with_interval(p)
                if ff:
                    hull = ff[3] == "hull"
                    bar(ax, xf(p), *ff[:3], scale=s, marker=FF_MARK, ms=10, color=c,
                        mfc="white" if hull else c, dotted=hull)
            if key in ("phi", "epsilon"):
                draw_eq15(ax, key, [xf(p) for p in gp], gp, c)
            if others:
                handles.append((Line2D([], [], color=c, marker="s", ls="none"), fields_text(gf, others)))
        write_csv(base + ".csv", DEPENDENCE_HEADER, [dependence_rows(p) for p in pts])
        handles = interval_handles(any(p.get("n_Ff", 0) for p in pts)) + handles
        if any(has_fs(p) and fs_with_interval(p)[3] == "hull" for p in pts) or \
                any((ff_with_interval(p) or [0, 0, 0, ""])[3] == "hull" for p in pts):
            handles.append((Line2D([], [], color="0.2", marker=FS_MARK, mfc="white", ls=":"),
                            "open: seeds' bracket hull,\nno statistical interval"))
        if key in ("phi", "epsilon"):
            handles.append((Line2D([], [], color="0.2", ls="--"), rf"Eq. (15), $B$ = {B_PAPER}"))
        if key == "epsilon" and max(p["epsilon"] for p in pts) / min(p["epsilon"] for p in pts) >= 5:
            log_axis_at(ax, sorted({p["epsilon"] for p in pts}))
        if key == "L":
            handles += paper_fig6_lines(ax, pts)
            fig6_fs_against_T(study, [p for p in pts if has_fs(p)], out)
        ax.set_xlabel(axis_label(xq))
        ax.set_ylabel(axis_label("F_scaled" if any(p.get("n_Ff", 0) for p in pts) else "Fs_scaled"))
        ax.set_title(study_title(study, pts, POINT_KEYS))
        ax.legend(*zip(*handles), loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False)
        save(fig, base)


def log_axis_at(ax, values):
    """A log x axis ticked at the values themselves (a decade's one tick says little)."""
    ax.set_xscale("log")
    ax.set_xticks(values)
    ax.set_xticklabels([f"{v:g}" for v in values])
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())


def paper_fig6_lines(ax, pts):
    """The paper's Fig. 6: F_s L/(8 eps) close to 2 and 5 at phi 0.70 and 0.82, independent of
    L, and its fit of F_f L/(8 eps) at phi 0.70, where the study has those phi."""
    xs = sorted({1 / p["L"] for p in pts} | {0.0})
    handles = []
    for phi, level, colour in ((0.70, 2.0, "g"), (0.82, 5.0, "m")):
        if any(abs(p["phi"] - phi) < 1e-9 for p in pts):
            ax.plot(xs, [level] * len(xs), colour + "--", lw=1.0)
            handles.append((Line2D([], [], color=colour, ls="--"),
                            rf"paper $F_s L/(8\varepsilon)\approx{level:g}$ ($\phi$ = {phi:.2f})"))
    if any(p.get("n_Ff", 0) > 0 for p in pts) and any(abs(p["phi"] - 0.70) < 1e-9 for p in pts):
        ax.plot(xs, [1.9 + 60 * x for x in xs], "b:", lw=1.0)
        handles.append((Line2D([], [], color="b", ls=":"), r"paper $F_f$ fit $1.9+60/L$ ($\phi$ = 0.70)"))
    return handles


# --- phase diagram ---------------------------------------------------------------------------

REGIONS = (("arrested", "#c6dbef"), ("hysteresis: arrested or fluid by history", "#fdd49e"),
           ("fluid", "#fcbba1"))


def phase_panel(ax, pts, any_ff):
    """F_e against phi at one (eps, L): the regions below F_s, between F_s and F_f, above F_f,
    shaded over the phi that have an F_s (nothing is claimed beyond them)."""
    eps, L = pts[0]["epsilon"], pts[0]["L"]
    s_pts = [p for p in pts if has_fs(p)]
    highs = []
    for p in pts:
        if has_fs(p):
            fs = fs_with_interval(p)
            bar(ax, p["phi"], *fs[:3], marker=FS_MARK, ms=6, color="#08519c", zorder=3)
            highs += [v for v in fs[:3] if v is not None]
        ff = ff_with_interval(p)
        if ff:
            bar(ax, p["phi"], *ff[:3], marker=FF_MARK, ms=10, color="#a50f15", zorder=3)
            highs += [v for v in ff[:3] if v is not None]
    phis = [p["phi"] for p in s_pts]
    fs = [fs_with_interval(p)[0] for p in s_pts]
    ffs = [ff_with_interval(p) for p in s_pts]
    # Above F_f is fluid; where a point has no F_f (or one below F_s) the band closes at F_s.
    upper = [max(f, ff[0]) if ff else f for f, ff in zip(fs, ffs)]
    phi_grid = [phis[0] + (phis[-1] - phis[0]) * i / 100 for i in range(101)]
    eq = [8 * eps / L * eq15_scaled(x, eps) for x in phi_grid]
    ax.plot(phi_grid, eq, color="0.3", ls="--", lw=1.0)
    top = 1.08 * max(highs + eq)
    ax.plot(phis, fs, color="#08519c", lw=1.0)
    ax.plot(phis, [ff[0] if ff else math.nan for ff in ffs], color="#a50f15", lw=1.0)
    (_, c_arr), (_, c_hys), (_, c_flu) = REGIONS
    ax.fill_between(phis, 0, fs, color=c_arr, lw=0)
    ax.fill_between(phis, fs, upper, color=c_hys, lw=0)
    ax.fill_between(phis, upper, top, color=c_flu, lw=0)
    all_phi = [p["phi"] for p in pts]
    pad = 0.05 * (max(all_phi) - min(all_phi))
    ax.set_xlim(min(all_phi) - pad, max(all_phi) + pad)
    ax.set_ylim(0, top)
    ax.set_xlabel(axis_label("phi"))
    ax.set_ylabel(axis_label("F_e"))
    ax.set_title(fields_text(pts[0], ("epsilon", "L")))


def phase_diagram(study, out):
    """Where F_s spans two or more phi: F_e against phi per (eps, L), one panel each."""
    pts = [p for p in study["points"] if has_fs(p) or p.get("n_Ff", 0) > 0]
    panels = {}
    for p in sorted(pts, key=lambda q: (q["epsilon"], q["L"], q["phi"])):
        panels.setdefault((p["epsilon"], p["L"]), []).append(p)
    panels = [v for v in panels.values() if len({p["phi"] for p in v if has_fs(p)}) >= 2]
    if not panels:
        return
    base = os.path.join(out, f"{study['file_stem']}_phase_diagram")
    rows = []
    for v in panels:
        for p in v:
            fs = fs_with_interval(p) if has_fs(p) else None
            ff = ff_with_interval(p)
            rows.append([p["epsilon"], p["L"], p["phi"],
                         *(list(fs) if fs else ["", "", "", ""]),
                         *(list(ff) if ff else ["", "", "", ""]),
                         8 * p["epsilon"] / p["L"] * eq15_scaled(p["phi"], p["epsilon"])])
    for r in rows:  # the interval's source in words
        r[6] = INTERVAL_FROM.get(r[6], r[6])
        r[10] = INTERVAL_FROM.get(r[10], r[10])
    write_csv(base + ".csv", ["epsilon", "L", "phi", "F_s", "F_s_low", "F_s_high",
                              "F_s_interval_from", "F_f", "F_f_low", "F_f_high",
                              "F_f_interval_from", "F_s_eq15_B045"], [[blank(c) for c in r] for r in rows])
    any_ff = any(p.get("n_Ff", 0) for v in panels for p in v)
    fig, axes = panel_grid(len(panels), width=4.4, height=3.8)
    for ax, v in zip(axes, panels):
        phase_panel(ax, v, any_ff)
    if len(panels) == 1:  # one panel: its title says all
        axes[0].set_title(f"{study['name']}: phase diagram, {fields_text(panels[0][0], ('epsilon', 'L'))}")
    else:
        fig.suptitle(study["name"] + ": phase diagram")
    regions = [r for r in REGIONS if any_ff or not r[0].startswith("hysteresis")]
    handles = [(Patch(fc=c), n) for n, c in reversed(regions)]
    handles += [(Line2D([], [], color="#08519c", marker=FS_MARK, ls="none"), r"$F_s$, 95 % interval")]
    if any_ff:
        handles += [(Line2D([], [], color="#a50f15", marker=FF_MARK, ms=9, ls="none"),
                     r"$F_f$, 95 % interval")]
    handles += [(Line2D([], [], color="0.3", ls="--"), rf"$F_s$ of Eq. (15), $B$ = {B_PAPER}")]
    h, labels = zip(*handles)
    fig.legend(h, labels, loc="center left", bbox_to_anchor=(1.0, 0.5), frameon=False)
    save(fig, base)


# --- fig9: the collapse ----------------------------------------------------------------------

def collapse_bar(p):
    """A collapse point's y interval: its own 95 % [y_low, y_high] (the threshold model's, or
    the mean's -+ t_{n-1} se), else +-1.96 y_se (a store of before), else none; a threshold
    model's fallback gives its bracket hull, named as no interval."""
    lo, hi = p.get("y_low"), p.get("y_high")
    if lo is not None and hi is not None and hi > lo:
        if not p.get("statistical", True):
            return lo, hi, "no statistical interval: bracket hull (" + (p.get("source") or "") + ")"
        return lo, hi, "95 % interval (" + (p.get("source") or "") + ")"
    if p.get("y_se") is not None:
        return p["y"] - 1.96 * p["y_se"], p["y"] + 1.96 * p["y_se"], "+-1.96 y_se"
    return p["y"], p["y"], "none"


EPS_MARKERS = ("o", "s", "^", "D", "v", "P", "X")


def fig9_collapse(manifest, out):
    c = manifest.get("collapse")
    if not c or not c.get("points"):
        return
    pts = c["points"]
    # Named, as every figure, by its studies (their file stems, in the manifest's order), so
    # that plots of two studies into one folder do not overwrite each other's collapse.
    stems = [s["file_stem"] for s in manifest["studies"]
             if any(p["study"] == s["name"] for p in pts)]
    base = os.path.join(out, "+".join(stems) + "_fig9_collapse")
    write_csv(base + ".csv", ["study", "phi", "epsilon", "L", "x", "y", "low", "high", "source",
                              "bar_from"],
              [[p["study"], p["phi"], p["epsilon"], p["L"], p["x"], p["y"], *collapse_bar(p)[:2],
                p.get("source", ""), collapse_bar(p)[2]] for p in pts])
    studies = sorted({p["study"] for p in pts})
    epss = sorted({p["epsilon"] for p in pts})
    colour = dict(zip(studies, colours(len(studies), ordered=False)))
    marker = {e: EPS_MARKERS[i % len(EPS_MARKERS)] for i, e in enumerate(epss)}
    # Studies that share a state point share its runs, so their points coincide: open markers
    # a size larger per study show each as a ring around the last (none is hidden or moved).
    size = {st: 6 + 2.5 * i for i, st in enumerate(studies)}
    fig, ax = plt.subplots(figsize=(7.4, 5.0))
    for p in pts:
        lo, hi, _ = collapse_bar(p)
        bar(ax, p["x"], p["y"], lo, hi, marker=marker[p["epsilon"]], ms=size[p["study"]],
            mfc="none", mew=1.5, color=colour[p["study"]], zorder=3,
            dotted=not p.get("statistical", True))
    xs = [0, max(p["x"] for p in pts) * 1.1]
    handles = []
    fb = c.get("fit_B") or {}
    if fb.get("B") is not None:
        B = fb["B"]
        ax.plot(xs, [B * x for x in xs], "g-", lw=1.4)
        text = rf"fit: $B$ = {B:.3f}"
        if fb.get("B_low") is not None and fb.get("B_high") is not None:
            ax.fill_between(xs, [fb["B_low"] * x for x in xs], [fb["B_high"] * x for x in xs],
                            color="g", alpha=0.15, lw=0)
            text += f" [{fb['B_low']:.3f}, {fb['B_high']:.3f}] (95 %)"
        weighting = {"intervals": "weighted by the intervals", "scatter": "unweighted"}.get(
            fb.get("weighting"), fb.get("weighting", ""))
        handles.append((Line2D([], [], color="g"), text + (f"\n{weighting}, {fb.get('n', len(pts))} points")))
    ax.plot(xs, [B_PAPER * x for x in xs], "k--", lw=1.2)
    handles.append((Line2D([], [], color="k", ls="--"), rf"Eq. (15), paper $B$ = {B_PAPER}"))
    if any(not p.get("statistical", True) for p in pts):
        # Left out of a fit weighted by the intervals; in an unweighted one, every point counts.
        left_out = "; not in the fit" if fb.get("weighting") == "intervals" else ""
        handles.append((Line2D([], [], color="0.3", ls=":"),
                        "dotted: seeds' bracket hull, no\nstatistical interval" + left_out))
    if len(studies) > 1:  # one study, one eps: nothing for a legend entry to tell apart
        handles += [(Line2D([], [], color=colour[s], marker="s", ls="none"), s) for s in studies]
    if len(epss) > 1:
        handles += [(Line2D([], [], color="0.3", marker=marker[e], mfc="none", mew=1.5, ls="none"),
                     value_text("epsilon", e)) for e in epss]
    ax.set_xlim(left=0)
    ax.set_xlabel(axis_label("x15"))
    ax.set_ylabel(axis_label("Fs_scaled"))
    ax.set_title(r"Collapse of Eq. (15), $\phi_{\mathrm{rcp}}$ = " f"{PHI_RCP}; bars: 95 % intervals")
    ax.legend(*zip(*handles), loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False)
    save(fig, base)
    write_csv(base + "_fit.csv", ["line", "B", "B_low", "B_high", "weighting", "n"],
              [["fit", blank(fb.get("B")), blank(fb.get("B_low")), blank(fb.get("B_high")),
                fb.get("weighting", ""), fb.get("n", "")], ["paper", B_PAPER, "", "", "", ""]])


# --- driver ----------------------------------------------------------------------------------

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


PER_RUN = {"fig1": fig1_snapshot, "fig2": fig2_profiles, "fig3": fig3_series, "fig45": fig45_loop}


def main(manifest_path, out):
    with open(manifest_path) as f:
        manifest = json.load(f)
    os.makedirs(out, exist_ok=True)
    for study in manifest["studies"]:
        for name in figures_of(study):
            if name in PER_RUN:
                PER_RUN[name](study, out)
        fig678_dependence(study, out)  # draws only what the study varies
        phase_diagram(study, out)
    fig9_collapse(manifest, out)
    manifest["figures_shown"] = SHOWN
    # Whole or not at all: a full disk leaves the manifest wetsweep wrote, not half of it.
    with open(manifest_path + ".tmp", "w") as f:
        json.dump(manifest, f, indent=2)
    os.replace(manifest_path + ".tmp", manifest_path)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
