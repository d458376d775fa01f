#!/usr/bin/python3
"""The large-L answer from a store of large_L_intervals (studies/large_L/NOTES.md):

  - per point, F_s(T) L/(8 eps) at T_max/8, /4, /2 and T_max with the threshold model's 95 %
    intervals (or the seeds' bracket hull, marked, where it falls back), the not-converged mark,
    sigma over seeds with its interval, and the number of disks N;
  - sigma/F_s against N: the exponent b of sigma/F_s ~ N^b (Salerno and Robbins report -1/2 for
    yield stresses) by least squares over the points with a sigma interval;
  - F_s L/(8 eps) = A_inf + c L^(-1/nu) over L per phi, by the points' 95 % intervals (as
    +-1.96 standard errors), with nu fixed at 1.7 (Clark et al. 2018) and nu free: A_inf with its
    95 % interval from the profile of chi^2 (Delta chi^2 = 3.84, widened by the Birge ratio where
    the points scatter more than their intervals say);
  - the Kaplan-Meier survival curves of the forces nearest F_s at each L (figure).

Only points with a statistical interval enter a fit; the others are listed. Uses wetsweep's own
answers (results --json, results --runs-table --json), so withheld runs stay withheld.

  /usr/bin/python3 studies/large_L/analyse.py --db STORE [--study large_L_intervals] [--out DIR]
  /usr/bin/python3 studies/large_L/analyse.py --selftest   # the fit on synthetic points
"""
import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CHI2_95 = 3.841458820694124
Z975 = 1.959963984540054
NU_CLARK = 1.7


def wetsweep_json(exe, db, *args):
    out = subprocess.run([exe, "--db", db, *args], capture_output=True, text=True)
    if out.returncode not in (0, 1):  # 1: some runs failed or were withheld; still an answer
        sys.exit(f"analyse.py: wetsweep {' '.join(args)} exited {out.returncode}: {out.stderr}")
    return json.loads(out.stdout)


def fit_A(L, y, se, nu):
    """Weighted least squares of y = A + c L^(-1/nu) at fixed nu: (A, c, chi2)."""
    w = 1 / se ** 2
    X = np.column_stack([np.ones_like(L), L ** (-1 / nu)])
    WX = X * w[:, None]
    coef = np.linalg.solve(X.T @ WX, WX.T @ y)
    r = y - X @ coef
    return coef[0], coef[1], float(np.sum(w * r * r))


def chi2_at_A(L, y, se, nu, A):
    """min over c of chi2 with A fixed (c has a closed form)."""
    w = 1 / se ** 2
    u = L ** (-1 / nu)
    c = np.sum(w * u * (y - A)) / np.sum(w * u * u)
    r = y - A - c * u
    return float(np.sum(w * r * r))


def a_inf(L, y, se, nu=None):
    """A_inf with its 95 % profile interval; nu fixed, or free (profiled over a grid)."""
    L, y, se = map(np.asarray, (L, y, se))
    nus = [nu] if nu is not None else list(np.exp(np.linspace(np.log(0.3), np.log(10), 120)))
    best = min((fit_A(L, y, se, n)[2], n) for n in nus)
    chi2_min, nu_hat = best
    A_hat, c_hat, _ = fit_A(L, y, se, nu_hat)
    dof = len(L) - (2 if nu is not None else 3)
    birge = max(1.0, chi2_min / dof) if dof > 0 else 1.0
    level = chi2_min + CHI2_95 * birge
    span = 20 * float(np.max(se)) + abs(A_hat) + 1

    def profile(A):
        return min(chi2_at_A(L, y, se, n, A) for n in nus)

    def crossing(direction):
        step, a = span / 200, A_hat
        for _ in range(400):
            if profile(a + direction * step) > level:
                lo, hi = a, a + direction * step
                for _ in range(50):
                    mid = 0.5 * (lo + hi)
                    lo, hi = (mid, hi) if profile(mid) <= level else (lo, mid)
                return 0.5 * (lo + hi)
            a += direction * step
        return None  # the data leave it open on this side
    return {"A_inf": A_hat, "low": crossing(-1), "high": crossing(+1), "c": c_hat, "nu": nu_hat,
            "nu_fixed": nu is not None, "chi2": chi2_min, "dof": dof, "birge": birge, "n": len(L)}


def fmt(v, f="{:.3f}"):
    return "-" if v is None else f.format(v)


def analyse(db, study, out, exe):
    res = wetsweep_json(exe, db, "results", study, "--json")
    runs = wetsweep_json(exe, db, "results", study, "--runs-table", "--json")
    disks = {}
    for r in runs:
        if r.get("n_disks"):
            disks[(r["phi"], r["L"])] = r["n_disks"]
    rows, fits, km = [], [], []
    print(f"study {study} in {db}: {len(runs)} runs, "
          f"{sum(r['state'] == 'done' for r in runs)} done")
    print("| phi | L | N | seeds | trials | F_s L/(8 eps) at T_max/8, /4, /2 | at T_max [95 %] | "
          "converged in T | sigma/F_s [95 %] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for p in sorted(res.get("points", []), key=lambda q: (q["phi"], q["L"])):
        t = p.get("threshold_model") or {}
        if t.get("F_s") is None:
            continue
        s = p["L"] / (8 * p["epsilon"])
        by_T = {e["T"]: e for e in t.get("by_T", [])}
        T_max = t.get("T_max", 0)
        early = []
        for div in (8, 4, 2):
            e = by_T.get(T_max / div)
            early.append(fmt(e["F_s"] * s) if e and e.get("F_s") is not None else "-")
        stat = t.get("statistical", False)
        at = (f"{t['F_s'] * s:.3f} [{t['F_s_low'] * s:.3f}, {t['F_s_high'] * s:.3f}]" if stat else
              f"{t['F_s'] * s:.3f} (hull {t['F_s_low'] * s:.3f}-{t['F_s_high'] * s:.3f}, no interval)")
        sig = "-"
        if t.get("sigma") is not None:
            hi = t.get("sigma_high")
            top = "open" if hi is None else "{:.3f}".format(hi / t["F_s"])
            sig = "{:.3f} [{:.3f}, {}]".format(t["sigma"] / t["F_s"], t["sigma_low"] / t["F_s"], top)
        N = disks.get((p["phi"], p["L"]))
        print(f"| {p['phi']:g} | {p['L']:g} | {N or '-'} | {t['seeds']} | {t['trials']} | "
              f"{', '.join(early)} | {at} | {'yes' if t.get('converged_in_T', True) else 'NO'} | {sig} |")
        rows.append({"phi": p["phi"], "L": p["L"], "N": N, "y": t["F_s"] * s,
                     "low": t["F_s_low"] * s, "high": t["F_s_high"] * s, "statistical": stat,
                     "sigma_rel": (t["sigma"] / t["F_s"]) if t.get("sigma") else None,
                     "sigma_statistical": t.get("sigma") is not None and t.get("sigma_high") is not None})
        # The survival curves of the two forces nearest F_s.
        curves = sorted(t.get("survival", []), key=lambda c: abs(c["F_e"] - t["F_s"]))[:2]
        km.append((p, curves))
    # sigma / F_s against N.
    pts = [r for r in rows if r["sigma_rel"] and r["N"] and r["sigma_statistical"] and r["sigma_rel"] > 0]
    if len(pts) >= 3:
        x = np.log([r["N"] for r in pts])
        yv = np.log([r["sigma_rel"] for r in pts])
        A = np.column_stack([np.ones_like(x), x])
        coef, res2, *_ = np.linalg.lstsq(A, yv, rcond=None)
        r = yv - A @ coef
        dof = len(x) - 2
        s2 = float(r @ r) / dof if dof > 0 else float("nan")
        cov = s2 * np.linalg.inv(A.T @ A)
        t = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306}.get(dof, 2.2)
        b, b_se = coef[1], math.sqrt(cov[1, 1])
        print(f"\nsigma/F_s ~ N^b over {len(pts)} points: b = {b:.3f}, 95 % [{b - t * b_se:.3f}, "
              f"{b + t * b_se:.3f}] (least squares in logs; -1/2 is Salerno and Robbins')")
    else:
        print(f"\nsigma/F_s against N: {len(pts)} points with a sigma interval, 3 needed")
    # The finite-size fit per phi.
    print()
    for phi in sorted({r["phi"] for r in rows}):
        ok = [r for r in rows if r["phi"] == phi and r["statistical"]]
        left = [r["L"] for r in rows if r["phi"] == phi and not r["statistical"]]
        note = f" (left out, no statistical interval: L = {', '.join(f'{v:g}' for v in left)})" if left else ""
        for nu in (NU_CLARK, None):
            need = 3 if nu is not None else 4
            if len(ok) < need:
                print(f"phi {phi:g}: A_inf + c L^(-1/nu) with nu {'= 1.7' if nu else 'free'}: "
                      f"{len(ok)} points with an interval, {need} needed{note}")
                continue
            L = [r["L"] for r in ok]
            y = [r["y"] for r in ok]
            se = [(r["high"] - r["low"]) / (2 * Z975) for r in ok]
            f = a_inf(L, y, se, nu)
            fits.append({"phi": phi, **f})
            how = "fixed at 1.7" if nu else "free (best {:.2f})".format(f["nu"])
            print(f"phi {phi:g}: F_s L/(8 eps) = A_inf + c L^(-1/nu), nu "
                  f"{how}: A_inf = {f['A_inf']:.3f}, "
                  f"95 % [{fmt(f['low'])}, {fmt(f['high'])}], c = {f['c']:.3f}, chi2/dof = "
                  f"{f['chi2']:.2f}/{f['dof']} over {f['n']} points{note}")
    if out:
        os.makedirs(out, exist_ok=True)
        with open(os.path.join(out, "large_L_points.json"), "w") as fh:
            json.dump({"points": rows, "fits": fits}, fh, indent=1)
        draw(rows, fits, km, out)


def draw(rows, fits, km, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.6, 4.4))
    for phi, colour in zip(sorted({r["phi"] for r in rows}), ("C0", "C3", "C2")):
        rs = [r for r in rows if r["phi"] == phi]
        for r in rs:
            x = 1 / r["L"]
            ax.errorbar([x], [r["y"]], yerr=[[r["y"] - r["low"]], [r["high"] - r["y"]]], fmt="o",
                        color=colour, mfc=colour if r["statistical"] else "white", capsize=3)
        for f in fits:
            if f["phi"] == phi:
                xs = np.linspace(0, max(1 / r["L"] for r in rs) * 1.05, 60)
                ys = f["A_inf"] + f["c"] * (1 / np.maximum(xs, 1e-9)) ** (-1 / f["nu"])
                how = "= 1.7" if f["nu_fixed"] else "free ({:.1f})".format(f["nu"])
                ax.plot(xs, ys, ls="-" if f["nu_fixed"] else "--", color=colour, lw=1,
                        label=r"$\phi$ = {:g}: $A_\infty$ = {:.2f}, $\nu$ {}".format(
                            phi, f["A_inf"], how))
    ax.set_xlabel(r"$1/L$ (1/(R$_s$ + R$_l$))")
    ax.set_ylabel(r"$F_s L / (8\epsilon)$, 95 % interval (open: bracket hull)")
    ax.set_xlim(left=0)
    if fits:
        ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"large_L_fig6_fit.{ext}"), dpi=150)
    fig, ax = plt.subplots(figsize=(6.6, 4.4))
    for p, curves in km:
        for c in curves:
            ts = [0] + [q["t"] for q in c["points"]]
            S = [1] + [q["S"] for q in c["points"]]
            ax.step(ts, S, where="post", label=f"L {p['L']:g}, phi {p['phi']:g}, F_e {c['F_e']:.4g}")
    ax.set_xlabel(r"$t$ ($\tau$)")
    ax.set_ylabel("fraction of trials not yet arrested (Kaplan-Meier)")
    if km:
        ax.legend(fontsize=6, loc="best")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"large_L_survival.{ext}"), dpi=150)


def selftest():
    """Synthetic points y = 2 + 3 L^(-1/1.7) with known errors: A_inf found within its interval
    at nu fixed and free, and the interval wider with nu free."""
    rng = np.random.default_rng(2026)
    L = np.array([18, 24, 30, 40, 60, 80, 120], float)
    se = np.full_like(L, 0.03)
    covered = {True: 0, False: 0}
    width = {True: 0.0, False: 0.0}
    trials = 200
    for _ in range(trials):
        y = 2 + 3 * L ** (-1 / 1.7) + rng.normal(0, se)
        for fixed in (True, False):
            f = a_inf(L, y, se, NU_CLARK if fixed else None)
            covered[fixed] += f["low"] is not None and f["high"] is not None and f["low"] <= 2 <= f["high"]
            width[fixed] += (f["high"] - f["low"]) / trials if f["low"] is not None and f["high"] is not None else float("inf")
    for fixed in (True, False):
        print(f"nu {'fixed at 1.7' if fixed else 'free'}: A_inf = 2 covered in {covered[fixed]} of "
              f"{trials} synthetic studies, mean width {width[fixed]:.3f}")
    ok = covered[True] >= 0.9 * trials and covered[False] >= 0.88 * trials and width[False] > width[True]
    print("selftest:", "ok" if ok else "FAILED")
    return 0 if ok else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--db")
    ap.add_argument("--study", default="large_L_intervals")
    ap.add_argument("--out", help="folder for the points' JSON and the figures")
    ap.add_argument("--wetsweep", default=os.path.join(ROOT, "build/sweep/wetsweep"))
    ap.add_argument("--selftest", action="store_true")
    a = ap.parse_args()
    if a.selftest:
        return selftest()
    if not a.db:
        ap.error("--db STORE (or --selftest)")
    analyse(a.db, a.study, a.out, a.wetsweep)
    return 0


if __name__ == "__main__":
    sys.exit(main())
