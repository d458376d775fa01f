#!/usr/bin/python3
"""Side-by-side benchmark of wetsim against LAMMPS on the same scene (run by hand, not a test).

Entry point: studies/performance/lammps_side_by_side.sh (installs LAMMPS if missing). Run with /usr/bin/python3
(it needs h5py and numpy). Steps:

 1. wetsim prepares one configuration: a protocol-I packing (phi 0.7, a = 3/2 Hertz repulsion,
    C = 100, no bridges) driven by F_e cos(2 pi x / L) e_y for --drive tau, so that disks move
    and collide. Its last snapshot is written as a LAMMPS data file.
 2. Trajectory check: both codes advance that snapshot 1 step and --traj-steps steps (dt = 0.01)
    with repulsion and the field; unwrapped positions are compared per disk.
 3. Timing, repulsion only: --steps steps in both, minimal output.
 4. Timing, capillary scene: wetsim's hysteretic constant-force bridges (eps = --epsilon)
    against a LAMMPS emulation by bond_style table (constant force F_c = 1) + fix bond/create
    (touch) + fix bond/break (gap > eps). Only speeds are compared here.
Everything is printed and written to OUT/summary.json.

The drive and timing fields differ from a naive "F_e = 0.05 throughout" on purpose: without
bridges nothing dissipates energy, so a repulsion-only scene driven at F_e = 0.05 heats up
without bound, and at dt = 0.01 a hot a = 3/2 scene sooner or later squeezes a pair past
wetsim's overlap guard (0.5 of R_i + R_j; exit 3). Measured at L = 40: 50 tau of driving fails
after ~45 tau; after a 20 tau drive even the undriven run fails at ~80 tau. So the drive lasts
--drive = 10 tau (kinetic energy ~0.08 per disk), the repulsion timing runs at --timing-Fe = 0
(constant energy), and the capillary timing at --cap-Fe = 0.01 (it heats slowly: ~0.1 -> 0.4
per disk over 10000 steps; 0.02 trips the overlap guard before 10000 steps). The capillary
timing also lifts wetsim's energy-balance guard: bridge events at dt = 0.01 are resolved only
to first order in dt (the energy balance drifts by ~10 per tau), which is fine for a timing.
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np

DT = 0.01


def log(msg):
    print(msg, flush=True)


def run_cmd(cmd, cwd=None, env=None, timeout=None):
    """Runs cmd, returns (wall seconds, CompletedProcess). Raises on failure with its output."""
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=cwd, env=env, timeout=timeout, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError(f"command failed (rc {p.returncode}): {' '.join(cmd)}\n{p.stdout[-4000:]}")
    return wall, p


# ---------------------------------------------------------------- wetsim

def model_block(L, capillary, epsilon):
    return {"phi": 0.7, "epsilon": epsilon, "L": L, "exponent": 1.5, "C": 100.0,
            "capillary": capillary}


def run_wetsim(args, name, spec):
    """Writes OUT/name.spec.json, runs wetsim into OUT/name (fresh). Returns (dir, wall, result)."""
    spec_path = os.path.join(args.out, name + ".spec.json")
    run_dir = os.path.join(args.out, name)
    with open(spec_path, "w") as f:
        json.dump(spec, f, indent=1)
    if os.path.exists(run_dir):
        shutil.rmtree(run_dir)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    wall, _ = run_cmd([args.wetsim, "run", spec_path, "--out", run_dir, "--quiet"], env=env,
                      timeout=args.timeout)
    with open(os.path.join(run_dir, "result.json")) as f:
        result = json.load(f)
    return run_dir, wall, result


def find_key(obj, key):
    """First value of `key` anywhere in a nested JSON object."""
    if isinstance(obj, dict):
        if key in obj:
            return obj[key]
        for v in obj.values():
            r = find_key(v, key)
            if r is not None:
                return r
    elif isinstance(obj, list):
        for v in obj:
            r = find_key(v, key)
            if r is not None:
                return r
    return None


def read_frame(h5_path, frame=-1):
    """One frame of a wetsim run.h5, rows sorted by disk id."""
    with h5py.File(h5_path, "r") as f:
        p = f["particles/all"]
        ids = p["id"][:]
        order = np.argsort(ids)
        fr = {
            "ids": ids[order],
            "pos": p["position/value"][frame][order],
            "vel": p["velocity/value"][frame][order],
            "img": p["image/value"][frame][order],
            "radius": p["radius"][:][order],
            "species": p["species"][:][order] if "species" in p else None,
            "edges": p["box/edges"][:],
            "time": float(p["position/time"][frame]),
            "step": int(p["position/step"][frame]),
            "times": p["position/time"][:],
        }
    if fr["species"] is None:  # no species dataset: tell them apart by radius
        fr["species"] = (fr["radius"] > fr["radius"].mean()).astype(int)
    return fr


def unwrapped(fr):
    return fr["pos"] + fr["img"] * fr["edges"][None, :]


# ---------------------------------------------------------------- LAMMPS input

def radii():
    r_s = 1.0 / 2.4
    return r_s, 1.4 * r_s


def write_data(path, fr, hybrid_bond):
    """LAMMPS data file of one wetsim frame; type 1 small, type 2 large; atom id = index + 1."""
    L = fr["edges"]
    n = len(fr["ids"])
    with open(path, "w") as f:
        f.write(f"wetsim snapshot t = {fr['time']} (step {fr['step']})\n\n")
        f.write(f"{n} atoms\n2 atom types\n")
        if hybrid_bond:
            # room for new bonds and for the 1-2, 1-3, 1-4 lists that bond/create keeps
            f.write("0 bonds\n3 bond types\n8 extra bond per atom\n200 extra special per atom\n")
        f.write(f"\n0.0 {L[0]!r} xlo xhi\n0.0 {L[1]!r} ylo yhi\n-0.5 0.5 zlo zhi\n\n")
        if hybrid_bond:
            # atom_style hybrid sphere bond: id type x y z diameter density molecule ix iy iz
            f.write("Atoms # hybrid\n\n")
            for k in range(n):
                x, y = fr["pos"][k]
                ix, iy = fr["img"][k]
                f.write(f"{k + 1} {int(fr['species'][k]) + 1} {x!r} {y!r} 0.0 "
                        f"{2 * fr['radius'][k]!r} 1.0 {k + 1} {ix} {iy} 0\n")
        else:
            f.write("Atoms # sphere\n\n")
            for k in range(n):
                x, y = fr["pos"][k]
                ix, iy = fr["img"][k]
                f.write(f"{k + 1} {int(fr['species'][k]) + 1} {2 * fr['radius'][k]!r} 1.0 "
                        f"{x!r} {y!r} 0.0 {ix} {iy} 0\n")
        f.write("\nVelocities\n\n")
        for k in range(n):
            vx, vy = fr["vel"][k]
            f.write(f"{k + 1} {vx!r} {vy!r} 0.0 0.0 0.0 0.0\n")


def lammps_header(data_file, L, F_e, hybrid_bond):
    r_s, r_l = radii()
    style = "hybrid sphere bond" if hybrid_bond else "sphere"
    lines = [
        "units lj",
        "dimension 2",
        "boundary p p p",
        f"atom_style {style}",
        "comm_modify vel yes",
    ]
    if hybrid_bond:
        # bonded pairs must keep their pair (repulsion) force: weights 1, not the default 0
        lines.append("special_bonds lj/coul 1.0 1.0 1.0")
    lines += [
        f"read_data {data_file}",
        # mass pi R^2 (2D, density 1), set explicitly: the density column is not trusted in 2D
        f"set type 1 mass {math.pi * r_s * r_s!r}",
        f"set type 2 mass {math.pi * r_l * r_l!r}",
        # F = 100 sqrt(R_i R_j / (R_i + R_j)) delta^(3/2): no damping, no friction
        "pair_style granular",
        "pair_coeff * * hertz 100.0 0.0 tangential linear_nohistory 0.0 0.0",
        "neighbor 0.3 bin",
        "neigh_modify every 1 delay 0 check yes",
        "fix 1 all nve",
        "fix 2 all enforce2d",
    ]
    if F_e != 0.0:
        # wetsim's body force F_e cos(2 pi x / L) e_y per disk (not mass-weighted)
        lines += [f"variable fy atom {F_e!r}*cos(2.0*PI*x/{L!r})",
                  "fix 3 all addforce 0.0 v_fy 0.0"]
    lines.append(f"timestep {DT!r}")
    return lines


def bond_table(path, epsilon):
    """Linear bond potential E = F_c (r - sigma), force -1 (attractive), one table per pair type."""
    r_s, r_l = radii()
    sigmas = {"SS": 2 * r_s, "SL": r_s + r_l, "LL": 2 * r_l}
    npts = 2001
    with open(path, "w") as f:
        f.write("# constant attractive force F_c = 1: E(r) = r - sigma\n\n")
        for name, sig in sigmas.items():
            # from deep overlap (half the contact distance) to beyond rupture: covers every bond
            lo, hi = 0.4 * sig, sig + epsilon + 0.2
            f.write(f"{name}\nN {npts} FP 1.0 1.0\n\n")
            for k in range(npts):
                r = lo + (hi - lo) * k / (npts - 1)
                f.write(f"{k + 1} {r!r} {r - sig!r} -1.0\n")
            f.write("\n")
    return sigmas


def capillary_lines(table_file, epsilon):
    r_s, r_l = radii()
    sig = {"SS": 2 * r_s, "SL": r_s + r_l, "LL": 2 * r_l}
    lines = ["bond_style table linear 2001",
             f"bond_coeff 1 {table_file} SS",
             f"bond_coeff 2 {table_file} SL",
             f"bond_coeff 3 {table_file} LL"]
    # form on touch (r < sigma), every step; break once the gap exceeds eps, every step
    pairs = [("SS", 1, 1, 1), ("SL", 1, 2, 2), ("LL", 2, 2, 3)]
    for name, it, jt, bt in pairs:
        lines.append(f"fix c{name} all bond/create 1 {it} {jt} {sig[name]!r} {bt}")
    for name, it, jt, bt in pairs:
        lines.append(f"fix b{name} all bond/break 1 {bt} {sig[name] + epsilon!r}")
    return lines


def run_lammps(args, name, lines):
    """Writes OUT/lammps/name.in, runs it serially; returns (wall, log text)."""
    d = os.path.join(args.out, "lammps")
    in_path = os.path.join(d, name + ".in")
    log_path = os.path.join(d, name + ".log")
    with open(in_path, "w") as f:
        f.write("\n".join(lines) + "\n")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    wall, _ = run_cmd([args.lmp, "-in", in_path, "-log", log_path, "-screen", "none", "-nocite"],
                      cwd=d, env=env, timeout=args.timeout)
    with open(log_path) as f:
        return wall, f.read()


def read_dump_last(path):
    """Last snapshot of a `dump custom ... id x y ix iy` file: (step, ids, xy, img)."""
    with open(path) as f:
        lines = f.read().splitlines()
    starts = [k for k, s in enumerate(lines) if s.startswith("ITEM: TIMESTEP")]
    k = starts[-1]
    step = int(lines[k + 1])
    n = int(lines[k + 3])
    rows = np.array([list(map(float, s.split())) for s in lines[k + 9:k + 9 + n]])
    return step, rows[:, 0].astype(int), rows[:, 1:3], rows[:, 3:5].astype(int)


def parse_loop(log_text):
    m = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                   log_text)
    if not m:
        raise RuntimeError("no 'Loop time' line in the LAMMPS log")
    t, procs, steps, atoms = m[-1]
    return float(t), int(procs), int(steps), int(atoms)


# ---------------------------------------------------------------- steps of the benchmark

def trajectory_check(args, prep_h5, fr0, L):
    """Both codes advance the snapshot by `steps` steps; deviation of unwrapped positions."""
    out = {}
    u0 = unwrapped(fr0)
    for steps in sorted({1, args.traj_steps}):
        spec = {"model": model_block(L, False, args.epsilon),
                "numerics": {"integrator": "verlet", "dt": DT},
                "preparation": {"protocol": "snapshot", "snapshot_file": os.path.abspath(prep_h5),
                                "snapshot_frame": -1},
                "forcing": {"schedule": "fixed", "F_e": args.F_e, "duration": steps * DT},
                "output": {"series_every": steps * DT, "sample_every": steps * DT}}
        run_dir, _, _ = run_wetsim(args, f"traj_wetsim_{steps}", spec)
        w0 = read_frame(os.path.join(run_dir, "run.h5"), 0)
        w1 = read_frame(os.path.join(run_dir, "run.h5"), -1)
        if w1["step"] - w0["step"] != steps or abs(w1["time"] - w0["time"] - steps * DT) > 1e-9:
            raise RuntimeError(f"wetsim frames: first t = {w0['time']} step {w0['step']}, "
                               f"last t = {w1['time']} step {w1['step']}; expected {steps} steps")
        start_dev = np.abs(w0["pos"] - fr0["pos"]).max()
        # displacement from wetsim's own first frame, added to the snapshot's unwrapped positions
        # (so a reset of the image flags at the snapshot start cannot matter)
        uw = u0 + (unwrapped(w1) - unwrapped(w0))

        dump = f"traj_{steps}.dump"
        lines = lammps_header("snapshot.data", L, args.F_e, False) + [
            "thermo_style custom step pe ke",
            f"thermo {steps}",
            f"dump d all custom {steps} {dump} id x y ix iy",
            'dump_modify d sort id format line "%d %.17g %.17g %d %d"',
            f"run {steps}",
        ]
        run_lammps(args, f"traj_{steps}", lines)
        lstep, lids, lxy, limg = read_dump_last(os.path.join(args.out, "lammps", dump))
        if lstep != steps or not np.array_equal(lids, np.arange(1, len(u0) + 1)):
            raise RuntimeError(f"LAMMPS dump: step {lstep}, ids not 1..N as expected")
        ul = lxy + limg * L
        dev = np.linalg.norm(uw - ul, axis=1)
        disp = np.linalg.norm(uw - u0, axis=1)
        out[str(steps)] = {
            "steps": steps, "t": steps * DT,
            "max_deviation": float(dev.max()), "rms_deviation": float(np.sqrt(np.mean(dev ** 2))),
            "worst_disk_id": int(np.argmax(dev)),
            "max_displacement": float(disp.max()), "rms_displacement": float(np.sqrt(np.mean(disp ** 2))),
            "wetsim_start_vs_snapshot_max": float(start_dev),
        }
        log(f"  {steps:5d} steps: max |dr| = {dev.max():.3e}, rms = {np.sqrt(np.mean(dev**2)):.3e}"
            f"   (disks moved up to {disp.max():.3f}, rms {np.sqrt(np.mean(disp**2)):.3f})")
    return out


def timing(args, L, prep_h5, capillary, F_e):
    """--steps steps of the same scene in both codes. Returns the two table rows (a row with
    an "error" key where that code's run failed)."""
    tag = "capillary" if capillary else "repulsion"
    steps = args.steps
    duration = steps * DT
    every = min(100.0, duration)
    spec = {"model": model_block(L, capillary, args.epsilon),
            "numerics": {"integrator": "verlet", "dt": DT},
            "preparation": {"protocol": "snapshot", "snapshot_file": os.path.abspath(prep_h5),
                            "snapshot_frame": -1},
            "forcing": {"schedule": "fixed", "F_e": F_e, "duration": duration},
            "output": {"series_every": every, "sample_every": every},
            "checkpoint": {"every_seconds": 1e6}}
    if capillary:
        # Bridge events at dt = 0.01 are badly resolved (first order in dt): the energy balance
        # drifts by ~10 per tau here, far past the default guard. Timing only, so the guard is
        # lifted; the overlap guard stays.
        spec["guards"] = {"max_energy_error": 1e9}
    rows = []
    for kernel in args.pair_kernels:
        rows.append(wetsim_timing(args, tag, spec, kernel, capillary))
    rows += lammps_timing(args, tag, L, F_e, capillary, steps)
    return rows


def wetsim_timing(args, tag, spec_in, kernel, capillary):
    """One wetsim timing run with numerics.pair_kernel = kernel: its table row."""
    spec = json.loads(json.dumps(spec_in))
    spec["numerics"]["pair_kernel"] = kernel
    code = f"wetsim-{kernel}"
    try:
        run_dir, wall, res = run_wetsim(args, f"time_{tag}_wetsim_{kernel}", spec)
        perf = res.get("performance", {})
        n = int(res["n_disks"])
        w_steps = int(res["steps_taken"])
        w_rate = find_key(res, "particle_steps_per_second")
        row = {"code": code, "scene": tag, "particles": n, "steps": w_steps,
               "wall_s": float(perf.get("wall_seconds", 0.0)), "process_wall_s": wall,
               "particle_steps_per_s": float(w_rate) if w_rate else n * w_steps / wall,
               "max_overlap": res.get("max_overlap"),
               "rebuilds": perf.get("neighbour_rebuilds_this_session")}
        with h5py.File(os.path.join(run_dir, "run.h5"), "r") as f:
            ser = f["observables/series"]
            row["kinetic_per_disk_end"] = float(ser["kinetic"][-1]) / n
            row["t_end"] = float(ser["t"][-1])
            if capillary:
                row["bridges_end"] = int(ser["bridges"][-1])
    except RuntimeError as e:
        log(f"  wetsim timing run FAILED:\n{e}")
        row = {"code": code, "scene": tag, "error": str(e)[-2000:]}
    return row


def lammps_timing(args, tag, L, F_e, capillary, steps):
    """The same scene in LAMMPS: a list of one table row."""
    rows = []
    data = "snapshot_bond.data" if capillary else "snapshot.data"
    lines = lammps_header(data, L, F_e, capillary)
    if capillary:
        lines += capillary_lines("capillary.table", args.epsilon)
    lines += ["thermo_style custom step pe ke" + (" bonds" if capillary else ""),
              "thermo 1000", f"run {steps}"]
    try:
        lwall, text = run_lammps(args, f"time_{tag}", lines)
        t, procs, lsteps, atoms = parse_loop(text)
    except RuntimeError as e:
        what = "capillary emulation" if capillary else "repulsion run"
        log(f"  LAMMPS {what} FAILED:\n{e}")
        rows.append({"code": "LAMMPS", "scene": tag, "error": str(e)[-2000:]})
        return rows
    row = {"code": "LAMMPS", "scene": tag, "particles": atoms, "steps": lsteps, "wall_s": t,
           "process_wall_s": lwall, "procs": procs, "particle_steps_per_s": atoms * lsteps / t}
    m = re.search(r"Neighbor list builds = (\d+)", text)
    if m:
        row["rebuilds"] = int(m.group(1))
    pat = r"^\s*(\d+)\s+(\S+)\s+(\S+)" + (r"\s+(\d+)" if capillary else "") + r"\s*$"
    thermo = re.findall(pat, text, re.M)
    if thermo:
        row["kinetic_per_disk_end"] = float(thermo[-1][2])  # thermo ke: per atom (lj units)
        row["t_end"] = int(thermo[-1][0]) * DT
        if capillary:
            row["bridges_end"] = int(thermo[-1][3])
    row["warnings"] = sorted(set(re.findall(r"^WARNING: (.*)$", text, re.M)))
    for w in row["warnings"]:
        log(f"  LAMMPS warning: {w}")
    rows.append(row)
    return rows


def best_of(args, L, prep_h5, capillary, F_e):
    """timing() --repeat times, the two codes taking turns (a shared or virtual machine's speed
    drifts by tens of percent over minutes): per code the fastest run, with every rate kept."""
    runs = [timing(args, L, prep_h5, capillary, F_e) for _ in range(args.repeat)]
    best = []
    for code in [f"wetsim-{k}" for k in args.pair_kernels] + ["LAMMPS"]:
        mine = [r for rows in runs for r in rows if r["code"] == code]
        ok = [r for r in mine if "error" not in r]
        if not ok:
            best.append(mine[0])
            continue
        top = dict(max(ok, key=lambda r: r["particle_steps_per_s"]))
        top["all_rates"] = [r["particle_steps_per_s"] for r in ok]
        best.append(top)
    return best


def print_table(title, rows):
    log(f"\n{title}")
    log(f"  {'code':12s} {'particles':>9s} {'steps':>7s} {'wall s':>9s} {'particle-steps/s':>17s}"
        f" {'rebuilds':>8s}")
    for r in rows:
        if "error" in r:
            log(f"  {r['code']:12s}  failed: see above / summary.json")
            continue
        rates = ", ".join(f"{x:.3g}" for x in r.get("all_rates", []))
        log(f"  {r['code']:12s} {r['particles']:9d} {r['steps']:7d} {r['wall_s']:9.3f}"
            f" {r['particle_steps_per_s']:17.4g} {str(r.get('rebuilds', '')):>8s}"
            + (f"   (best of {rates})" if rates else ""))
    lmp = [r for r in rows if r["code"] == "LAMMPS" and "error" not in r]
    ratios = {}
    for r in rows:
        if r["code"] == "LAMMPS" or "error" in r or not lmp:
            continue
        ratios[r["code"]] = r["particle_steps_per_s"] / lmp[0]["particle_steps_per_s"]
        log(f"  ratio {r['code']} / LAMMPS = {ratios[r['code']]:.3f}")
    return ratios


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    repo = os.path.dirname(os.path.dirname(here))  # studies/performance -> the repository
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--L", type=float, default=40.0)
    ap.add_argument("--steps", type=int, default=10000, help="steps of the timing runs")
    ap.add_argument("--wetsim", default=os.path.join(repo, "build", "sim", "wetsim"))
    ap.add_argument("--out", default="/tmp/lammps_side_by_side")
    ap.add_argument("--lmp", default=shutil.which("lmp") or "lmp")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--epsilon", type=float, default=0.01, help="bridge rupture gap s_c = eps")
    ap.add_argument("--F-e", dest="F_e", type=float, default=0.05,
                    help="field of the drive and of the trajectory check")
    ap.add_argument("--drive", type=float, default=10.0,
                    help="tau of driving after the packing (repulsion only, no dissipation: "
                         "50 tau at F_e = 0.05 heats the scene past wetsim's overlap guard)")
    ap.add_argument("--traj-steps", type=int, default=100)
    ap.add_argument("--timing-Fe", dest="timing_Fe", type=float, default=0.0,
                    help="field of the repulsion timing runs (0: constant energy)")
    ap.add_argument("--cap-Fe", dest="cap_Fe", type=float, default=0.01,
                    help="field of the capillary timing runs (0.05 heats the scene past the "
                         "overlap guard within 10000 steps at dt = 0.01)")
    ap.add_argument("--timeout", type=float, default=3600, help="seconds per child process")
    ap.add_argument("--pair-kernels", dest="pair_kernels", default="half,full",
                    type=lambda v: [k for k in v.split(",") if k],
                    help="numerics.pair_kernel of wetsim's timing runs, each beside LAMMPS")
    ap.add_argument("--repeat", type=int, default=3,
                    help="timing runs per code, taking turns; the fastest of each is compared")
    args = ap.parse_args()
    bad = [k for k in args.pair_kernels if k not in ("half", "full")]
    if bad or not args.pair_kernels:
        ap.error(f"--pair-kernels: {','.join(bad) or 'empty'} (allowed: half, full)")
    args.wetsim = os.path.abspath(args.wetsim)
    args.out = os.path.abspath(args.out)
    os.makedirs(os.path.join(args.out, "lammps"), exist_ok=True)
    if not os.access(args.wetsim, os.X_OK):
        sys.exit(f"wetsim not found at {args.wetsim}")

    summary = {"args": vars(args), "dt": DT}
    try:
        v = subprocess.run([args.lmp, "-h"], stdout=subprocess.PIPE, text=True, timeout=60).stdout
        m = re.search(r"Large-scale Atomic/Molecular Massively Parallel Simulator - (.*)", v)
        summary["lammps_version"] = m.group(1).strip() if m else "unknown"
    except Exception as e:  # noqa: BLE001
        sys.exit(f"cannot run {args.lmp}: {e}")
    log(f"wetsim: {args.wetsim}\nLAMMPS: {args.lmp} ({summary['lammps_version']})\nout: {args.out}")

    # 1. preparation
    L = args.L
    log(f"\n[1] preparation: protocol I, L = {L:g}, phi = 0.7, a = 3/2, C = 100, "
        f"then F_e = {args.F_e:g} for {args.drive:g} tau")
    spec = {"model": model_block(L, False, args.epsilon),
            "numerics": {"integrator": "verlet", "dt": DT},
            "preparation": {"protocol": "I", "seed": args.seed},
            "forcing": {"schedule": "fixed", "F_e": args.F_e, "duration": args.drive},
            "output": {"series_every": 1.0}}
    prep_dir, wall, res = run_wetsim(args, "prep", spec)
    prep_h5 = os.path.join(prep_dir, "run.h5")
    fr0 = read_frame(prep_h5, -1)
    n = len(fr0["ids"])
    if not np.allclose(fr0["edges"], [L, L]):
        raise RuntimeError(f"box edges {fr0['edges']} != L = {L}")
    r_s, r_l = radii()
    rr = np.where(fr0["species"] == 0, r_s, r_l)
    if np.abs(rr - fr0["radius"]).max() > 1e-12:
        raise RuntimeError("radii do not match R_s = 1/2.4, R_l = 1.4/2.4 by species")
    m = math.pi * fr0["radius"] ** 2
    ke = 0.5 * float(np.sum(m[:, None] * fr0["vel"] ** 2))
    log(f"  N = {n} ({int(np.sum(fr0['species'] == 0))} small), snapshot t = {fr0['time']:g} "
        f"(step {fr0['step']}), kinetic energy per disk {ke / n:.4f}, wall {wall:.1f} s")
    summary["preparation"] = {"n_disks": n, "snapshot_time": fr0["time"], "snapshot_step": fr0["step"],
                              "kinetic_per_disk": ke / n, "run_dir": prep_dir}
    write_data(os.path.join(args.out, "lammps", "snapshot.data"), fr0, False)
    write_data(os.path.join(args.out, "lammps", "snapshot_bond.data"), fr0, True)
    bond_table(os.path.join(args.out, "lammps", "capillary.table"), args.epsilon)

    # 2. trajectory check
    log(f"\n[2] trajectory check: repulsion + field F_e = {args.F_e:g}, dt = {DT:g}")
    summary["trajectory"] = trajectory_check(args, prep_h5, fr0, L)
    worst = summary["trajectory"][str(args.traj_steps)]["max_deviation"]
    verdict = "agree" if worst < 1e-6 else "DISAGREE (mapping of mass, force law, field or time origin?)"
    log(f"  -> {verdict}")
    summary["trajectory_verdict"] = verdict

    # 3. timing, repulsion
    log(f"\n[3] timing, repulsion only, F_e = {args.timing_Fe:g}, {args.steps} steps "
        f"(serial, OMP_NUM_THREADS=1)")
    rows = best_of(args, L, prep_h5, False, args.timing_Fe)
    summary["timing_repulsion"] = {"rows": rows,
                                   "ratios_over_lammps": print_table("repulsion", rows)}

    # 4. timing, capillary
    log(f"\n[4] timing, capillary bridges (eps = {args.epsilon:g}), F_e = {args.cap_Fe:g}, "
        f"{args.steps} steps")
    crow = best_of(args, L, prep_h5, True, args.cap_Fe)
    cratio = print_table("capillary (LAMMPS: bond_style table + fix bond/create + bond/break)", crow)
    summary["timing_capillary"] = {"rows": crow, "ratios_over_lammps": cratio}
    lrep = [r for r in rows if r["code"] == "LAMMPS"][0]
    lcap = [r for r in crow if r["code"] == "LAMMPS"][0]
    pairs = [("LAMMPS", lrep, lcap)]
    for k in args.pair_kernels:
        code = f"wetsim-{k}"
        pairs.append((code, [r for r in rows if r["code"] == code][0],
                      [r for r in crow if r["code"] == code][0]))
    for code, rep, cap in pairs:
        if "error" in rep or "error" in cap:
            continue
        q = cap["particle_steps_per_s"] / rep["particle_steps_per_s"]
        summary["timing_capillary"][f"{code.lower()}_capillary_over_repulsion"] = q
        log(f"  {code} capillary / {code} repulsion speed = {q:.3f}")
    for code, rep, cap in pairs[1:]:
        for tag, w, l in (("repulsion", rep, lrep), ("capillary", cap, lcap)):
            log(f"  {tag}: kinetic energy per disk at the end: {code} "
                f"{w.get('kinetic_per_disk_end', float('nan')):.4f}, LAMMPS "
                f"{l.get('kinetic_per_disk_end', float('nan')):.4f} (start "
                f"{summary['preparation']['kinetic_per_disk']:.4f})")
        if "bridges_end" in cap or "bridges_end" in lcap:
            log(f"  capillary: bridges at the end: {code} {cap.get('bridges_end', '?')}, "
                f"LAMMPS {lcap.get('bridges_end', '?')}")

    try:
        summary["load_average"] = os.getloadavg()
    except OSError:
        pass
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    log(f"\nsummary: {os.path.join(args.out, 'summary.json')}")


if __name__ == "__main__":
    main()
