#!/usr/bin/env python3
"""The fault campaign's kill parts (issue 12): random kill -9 and signals, seeded and printed,
then a bit-for-bit comparison with the same work done without interruption.

  fault_campaign.py kill  --build DIR --work DIR [--seed S] [--kills N]
      Four small studies in one store (fixed-force runs, ramps, a bisection, fluidization
      branches). A reference store runs them straight; a campaign store runs them while the
      driver, single workers or everything are killed with SIGKILL at random moments, resuming
      each time, until the work is done; then a fresh campaign store again (a round), until at
      least N kills have landed. After each round every run's
      result.json (less its timings), run.h5 datasets and final state must equal the
      reference's; the store must pass PRAGMA integrity_check and hold the same runs, all done,
      none duplicated, and `wetsweep verify` must pass.

  fault_campaign.py corrupt --build DIR --work DIR [--seed S] [--flips N]
      On the kill campaign's reference store (run `kill` first with the same --work): N times
      for each of result.json, spec.json, run.h5, checkpoint.bin and the database, one byte of
      one file (a random run, a random offset) is flipped, `wetsweep verify STUDY` judges, and
      the file is restored. A flip verify misses is counted harmless only if the file still
      holds the same content (run.h5: every dataset and the spec attribute; JSON: the same
      value; the database: the same rows), else it is a failure.

  fault_campaign.py month --build DIR --work DIR [--seed S] [--interruptions N] [--tau T]
      One hysteresis run at L = 18 (ramp down and up, long holds, a snapshot every 100 tau):
      straight, and interrupted N times at random by SIGTERM, SIGKILL or SIGUSR1, resumed each
      time. Prints the largest loss of work after a SIGKILL and the checkpoints' cost.

Every random choice comes from the printed seed: rerun with --seed S to replay a failure.
Exit 0 when everything matched, 1 otherwise.
"""
import argparse
import json
import os
import random
import re
import shutil
import signal
import sqlite3
import subprocess
import sys
import time

import h5py
import numpy as np


def log(msg):
    print(msg, flush=True)


# ---------------------------------------------------------------- comparison

def h5_datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.setdefault(n, np.asarray(o[()])) if isinstance(o, h5py.Dataset) else None)
    return out


def same_h5(a, b):
    da, db = h5_datasets(a), h5_datasets(b)
    if sorted(da) != sorted(db):
        return f"different datasets: {sorted(set(da) ^ set(db))}"
    for name in da:
        x, y = da[name], db[name]
        if x.shape != y.shape or x.dtype != y.dtype or x.tobytes() != y.tobytes():
            return f"{name} differs (shapes {x.shape} and {y.shape})"
    return ""


def physics_of(result):
    """result.json without what depends on the wall clock or the number of sessions."""
    r = dict(result)
    for k in ("performance", "checksum"):
        r.pop(k, None)
    return r


def compare_folders(ref, got):
    """'' if run folders ref and got hold the same run, else what differs."""
    for f in ("result.json", "run.h5"):
        if not os.path.exists(os.path.join(got, f)):
            return f"{got}/{f} missing"
    ra = physics_of(json.load(open(os.path.join(ref, "result.json"))))
    rb = physics_of(json.load(open(os.path.join(got, "result.json"))))
    if ra != rb:
        keys = sorted(k for k in set(ra) | set(rb) if ra.get(k) != rb.get(k))
        return f"result.json differs in {keys}"
    return same_h5(os.path.join(ref, "run.h5"), os.path.join(got, "run.h5"))


def final_state(wetsim, folder):
    """The final checkpoint's step, disks, bridges and sum v^2/2 as wetsim inspect prints them
    (the wall seconds are left out: they differ between sessions)."""
    out = subprocess.run([wetsim, "inspect", os.path.join(folder, "checkpoint.bin")],
                         capture_output=True, text=True, errors="replace").stdout
    return re.sub(r"wall seconds so far [0-9.]+, ", "", out.split(":", 1)[1])


# ---------------------------------------------------------------- the kill campaign

def small_studies(work, scale):
    common_prep = {"inflation_time": 5}
    ck = {"every_seconds": 0.5}  # frequent checkpoints: kills land between them
    base = {"model": {"L": 12, "phi": 0.7}, "preparation": common_prep, "checkpoint": ck}
    studies = {
        "k_fixed": {"measurement": "fixed",
                    "base": dict(base, forcing={"schedule": "fixed", "F_e": 0.012, "duration": 300 * scale}),
                    "axes": {"preparation.seed": {"from": 1, "to": 3}}},
        "k_ramp": {"measurement": "F_s",
                   "base": dict(base, forcing={"schedule": "ramp", "start": 0.03, "stop": 0.002,
                                               "step": 0.004, "hold": 60 * scale, "initial_hold": 60 * scale,
                                               "stop_at_transition": True}),
                   "axes": {"preparation.seed": {"from": 1, "to": 2}}},
        "k_bisection": {"measurement": "F_s_bisection", "base": base,
                        "bisection": {"low": 0.004, "high": 0.032, "tolerance": 0.004,
                                      "duration": 200 * scale, "arrested_time": 50},
                        "axes": {"preparation.seed": [1, 2]}},
        "k_branches": {"measurement": "F_f_branches",
                       "base": dict(base, forcing={"schedule": "ramp", "start": 0.03, "stop": 0.002,
                                                   "step": 0.004, "hold": 40, "initial_hold": 40,
                                                   "stop_at_transition": True}),
                       "branches": {"count": 2, "velocity_noise": 1e-3,
                                    "forcing": {"schedule": "ramp", "start": 0.006, "stop": 0.06,
                                                "step": 0.004, "hold": 40, "initial_hold": 40,
                                                "stop_at_transition": True}},
                       "axes": {"preparation.seed": [1]}},
    }
    paths = []
    os.makedirs(os.path.join(work, "studies"), exist_ok=True)
    for name, s in studies.items():
        s = dict(s, name=name, max_attempts=1000)  # kills are not the run's fault
        p = os.path.join(work, "studies", name + ".json")
        json.dump(s, open(p, "w"), indent=1)
        paths.append(p)
    return paths


def wetsweep(args, db, *rest):
    backend = ["--backend", args.backend] + (["--poll-seconds", "1"] if args.backend == "slurm" else [])
    if rest[0] not in ("launch", "resume"):
        backend = []
    return [args.wetsweep, "--db", db, "--jobs", "2", "--wetsim", args.wetsim, *backend, *rest]


def runs_of(db):
    """The run folders' folder of a store this script made: <store>.runs/ beside it."""
    return os.path.abspath(db) + ".runs"


def processes_under(folder):
    """pids of wetsim processes whose command line names a folder under `folder`."""
    out = subprocess.run(["pgrep", "-f", "wetsim run.*" + re.escape(folder)],
                         capture_output=True, text=True, errors="replace").stdout
    return [int(p) for p in out.split()]


def kill_all_under(folder):
    """SIGKILL every wetsim process working in a folder under `folder`."""
    for pid in processes_under(folder):
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def tail(path, chars=1500):
    try:
        with open(path, errors="replace") as f:
            return f.read()[-chars:]
    except OSError as e:
        return f"({path}: {e.strerror})"


def stuck_report(args, got_db, cmd, proc, err_path, seconds):
    """What a round that ran past --round-limit was doing: logged, so a hang is diagnosed from
    the test's output instead of ending in ctest's timeout with nothing to show."""
    log(f"  round still running after {seconds:.0f} s (--round-limit {args.round_limit:g}): "
        f"{' '.join(cmd[-2:])} pid {proc.pid} {'alive' if proc.poll() is None else 'exited'}")
    log("  its stderr (tail):\n" + tail(err_path))
    ps = subprocess.run(["pgrep", "-af", "wets"], capture_output=True, text=True, errors="replace")
    log("  processes:\n" + ps.stdout)
    try:
        st = subprocess.run(wetsweep(args, got_db, "status"), capture_output=True, text=True,
                            errors="replace", timeout=60)
        log("  wetsweep status:\n" + st.stdout[-2000:] + st.stderr[-500:])
    except subprocess.TimeoutExpired:
        log("  wetsweep status: no answer within 60 s")


def kill_round(args, rng, studies, got_db, kills, total_before):
    """One campaign store driven to the end under kills; returns False if a command failed, a
    resume kept failing or the round ran past --round-limit."""
    got_runs = os.path.dirname(got_db)
    os.makedirs(got_runs, exist_ok=True)
    queue = [wetsweep(args, got_db, "launch", p) for p in studies]
    t0 = time.time()
    failed_resumes = 0  # resumes in a row that exited 1 with no kill between them
    attempt = 0
    while True:
        cmd = queue[0] if queue else wetsweep(args, got_db, "resume")
        attempt += 1
        err_path = os.path.join(got_runs, f"driver{attempt}.stderr")  # kept for a post-mortem
        err_file = open(err_path, "w")
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err_file)
        killed = False
        while True:
            if time.time() - t0 > args.round_limit:
                stuck_report(args, got_db, cmd, proc, err_path, time.time() - t0)
                proc.kill()
                proc.wait()
                kill_all_under(got_runs)
                err_file.close()
                return False
            want_more = sum(kills.values()) < args.kills
            delay = rng.uniform(0.1, 1.5 * args.scale)
            target = rng.choice(["driver", "worker", "worker", "all"])
            try:
                proc.wait(timeout=delay)
            except subprocess.TimeoutExpired:
                pass
            if proc.poll() is not None:
                err_file.close()
                if proc.returncode != 0:
                    log(f"  {' '.join(cmd[-2:])} exited {proc.returncode}: "
                        f"{tail(err_path, 400).strip()}")
                    if proc.returncode != 1:  # 1: failed runs (reported by the checks)
                        return False
                if queue:
                    queue.pop(0)
                elif proc.returncode == 0:
                    return True
                else:
                    failed_resumes = 0 if killed else failed_resumes + 1
                    if failed_resumes >= 2:  # the same failure again: resuming will not end it
                        log(f"  resume exited 1 twice with no kill between: a run failed for good "
                            f"(stderr in {err_path})")
                        return False
                break
            if not want_more:
                continue  # enough kills: let it finish
            n = sum(kills.values()) + 1
            if target == "worker":
                pids = processes_under(got_runs)
                if not pids:
                    continue
                pid = rng.choice(sorted(pids))
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    continue  # it ended between the listing and the kill: nothing was killed
                kills["worker"] += 1
                killed = True
                log(f"  kill {n:3d} at {time.time() - t0:6.1f} s: SIGKILL worker {pid}")
                continue
            os.kill(proc.pid, signal.SIGKILL)
            if target == "all":
                kill_all_under(got_runs)
            proc.wait()
            err_file.close()
            kills[target] += 1
            failed_resumes = 0
            log(f"  kill {n:3d} at {time.time() - t0:6.1f} s: SIGKILL {target} "
                f"(during {' '.join(cmd[-2:]) if queue else 'resume'})")
            break


def check_round(args, names, ref_db, got_db):
    """What differs between a campaign store and the reference (an empty list: nothing)."""
    problems = []
    # The store: integrity, the same runs as the reference, all done, none twice.
    con = sqlite3.connect(got_db)
    ic = con.execute("PRAGMA integrity_check").fetchall()
    if ic != [("ok",)]:
        problems.append(f"integrity_check: {ic}")
    got = dict(con.execute("SELECT run_id, state FROM runs").fetchall())
    dup = con.execute("SELECT COUNT(*) - COUNT(DISTINCT run_id) FROM study_runs").fetchone()[0]
    ref = dict(sqlite3.connect(ref_db).execute("SELECT run_id, state FROM runs").fetchall())
    if set(got) != set(ref):
        problems.append(f"runs differ: {sorted(set(got) ^ set(ref))}")
    if dup:
        problems.append(f"{dup} duplicated study runs")
    stuck = {k: v for k, v in got.items() if v != ref.get(k)}
    if stuck:
        problems.append(f"runs in another state than the reference's: {stuck}")
    ref_root, got_root = runs_of(ref_db), runs_of(got_db)
    compared = 0
    for run_id, state in sorted(ref.items()):
        if state != "done":
            continue
        why = compare_folders(os.path.join(ref_root, run_id), os.path.join(got_root, run_id))
        if not why and final_state(args.wetsim, os.path.join(ref_root, run_id)) != \
                final_state(args.wetsim, os.path.join(got_root, run_id)):
            why = "final checkpoint state differs"
        if why:
            problems.append(f"{run_id}: {why}")
        compared += 1
    for name in names:
        a = subprocess.run(wetsweep(args, ref_db, "results", name, "--csv"), capture_output=True,
                           text=True, errors="replace")
        b = subprocess.run(wetsweep(args, got_db, "results", name, "--csv"), capture_output=True,
                           text=True, errors="replace")
        if a.stdout != b.stdout or b.returncode != 0:
            problems.append(f"results {name} differ:\n{a.stdout}\n{b.stdout}{b.stderr}")
    v = subprocess.run(wetsweep(args, got_db, "verify"), capture_output=True, text=True,
                       errors="replace")
    if v.returncode != 0:
        problems.append("verify: " + v.stdout[-800:])
    log(f"  compared {compared} runs (result.json, every run.h5 dataset, final state) and "
        f"{len(names)} studies' results; integrity_check {ic[0][0]}; "
        f"{len(got)} runs, {sum(1 for s in got.values() if s == 'done')} done")
    return problems


def kill_campaign(args):
    work = os.path.abspath(args.work)
    os.makedirs(work, exist_ok=True)
    studies = small_studies(work, args.scale)
    names = [os.path.splitext(os.path.basename(p))[0] for p in studies]
    ref_db = os.path.join(work, "ref", "wetsweep.sqlite")

    t0 = time.time()
    if not os.path.exists(ref_db + ".done"):
        for p in studies:
            r = subprocess.run([args.wetsweep, "--db", ref_db, "--jobs", "2", "--wetsim", args.wetsim,
                                "launch", p], capture_output=True, text=True, errors="replace")
            if r.returncode != 0:
                log(f"reference launch {p} failed:\n{r.stdout}{r.stderr}")
                return 1
        open(ref_db + ".done", "w").close()
    log(f"reference: {len(names)} studies straight in {time.time() - t0:.1f} s")

    rng = random.Random(args.seed)
    log(f"kill campaign on the {args.backend} backend: seed {args.seed}, at least {args.kills} "
        f"kills (replay: fault_campaign.py kill --seed {args.seed} --kills {args.kills} "
        f"--scale {args.scale:g} --backend {args.backend})")
    # Rounds: a fresh campaign store each, driven to the end under kills and checked against the
    # reference, until the kills add up (the work may end before enough have landed).
    kills = {"driver": 0, "worker": 0, "all": 0}
    problems = []
    rounds = 0
    t0 = time.time()
    while sum(kills.values()) < args.kills or rounds == 0:
        rounds += 1
        got_db = os.path.join(work, f"campaign{rounds}", "wetsweep.sqlite")
        before = sum(kills.values())
        log(f" round {rounds}: {got_db}")
        if not kill_round(args, rng, studies, got_db, kills, before):
            problems.append(f"round {rounds}: a command failed, or the round ran past --round-limit (above)")
            break
        log(f"  round {rounds} done after {sum(kills.values()) - before} kills")
        problems += [f"round {rounds}: {p}" for p in check_round(args, names, ref_db, got_db)]
        if sum(kills.values()) == before:
            problems.append(f"round {rounds}: no kill landed")
            break
    total = sum(kills.values())
    log(f"campaign done in {time.time() - t0:.1f} s: {total} kills in {rounds} rounds: "
        f"{kills['driver']} driver, {kills['worker']} single worker, {kills['all']} everything")
    for p in problems:
        log("PROBLEM " + p)
    log("kill campaign: " + ("PASSED" if not problems else f"FAILED ({len(problems)} problems)"))
    return 0 if not problems else 1


# ---------------------------------------------------------------- corruption

def same_content(kind, original, damaged):
    if kind == "run.h5":
        try:
            with h5py.File(original, "r") as a, h5py.File(damaged, "r") as b:
                if a.attrs["spec"] != b.attrs["spec"]:
                    return False
            return same_h5(original, damaged) == ""
        except Exception:
            return False
    if kind in ("result.json", "spec.json"):
        try:
            return json.load(open(original)) == json.load(open(damaged))
        except Exception:
            return False
    if kind == "wetsweep.sqlite":
        try:
            dump = lambda f: list(sqlite3.connect(f).iterdump())
            return dump(original) == dump(damaged)
        except Exception:
            return False
    return False  # checkpoint.bin: every byte is covered by its checksum


def reports(args, db):
    """Every study's `results --json`: what a user is told."""
    names = [r[0] for r in sqlite3.connect(db).execute("SELECT name FROM studies ORDER BY name")]
    return [subprocess.run([args.wetsweep, "--db", db, "--wetsim", args.wetsim, "results", n, "--json"],
                           capture_output=True, text=True, errors="replace").stdout for n in names]


def changed_tables(original, damaged):
    try:
        a = set(sqlite3.connect(original).iterdump())
        b = set(sqlite3.connect(damaged).iterdump())
    except Exception as e:
        return f"unreadable ({e})"
    tables = sorted({re.match(r'INSERT INTO "?(\w+)', x).group(1) if x.startswith("INSERT") else "schema"
                     for x in a ^ b})
    return "+".join(tables) or "none"


def corrupt(args):
    work = os.path.abspath(args.work)
    db = os.path.join(work, "ref", "wetsweep.sqlite")
    if not os.path.exists(db + ".done"):
        sys.exit(f"fault_campaign.py corrupt: {db}: run the kill part with --work {args.work} first")
    root = runs_of(db)
    con = sqlite3.connect(db)
    runs = con.execute("SELECT s.run_id, t.name FROM study_runs s JOIN studies t ON t.id = s.study_id "
                       "JOIN runs r ON r.run_id = s.run_id WHERE r.state = 'done'").fetchall()
    con.close()
    rng = random.Random(args.seed)
    log(f"corruption: seed {args.seed}, {args.flips} flips per file kind "
        f"(replay: fault_campaign.py corrupt --seed {args.seed} --flips {args.flips})")
    scratch = os.path.join(work, "flip.bak")
    failures = 0
    clean_reports = reports(args, db)
    for kind in ("result.json", "spec.json", "run.h5", "checkpoint.bin", "wetsweep.sqlite"):
        detected = harmless = missed = 0
        unreported = {}
        for _ in range(args.flips):
            run_id, study = rng.choice(runs)
            path = db if kind == "wetsweep.sqlite" else os.path.join(root, run_id, kind)
            shutil.copyfile(path, scratch)
            size = os.path.getsize(path)
            at = rng.randrange(size)
            try:
                with open(path, "r+b") as f:
                    f.seek(at)
                    b = f.read(1)[0]
                    f.seek(at)
                    f.write(bytes([b ^ (1 << rng.randrange(8))]))
                # A database flip may hit any study's rows: verify them all.
                scope = [] if kind == "wetsweep.sqlite" else [study]
                v = subprocess.run([args.wetsweep, "--db", db, "--wetsim", args.wetsim, "verify",
                                    *scope], capture_output=True, text=True, errors="replace")
                if v.returncode != 0:
                    detected += 1
                elif same_content(kind, scratch, path):
                    harmless += 1
                elif kind == "wetsweep.sqlite" and reports(args, db) == clean_reports:
                    # A column no report reads (a timestamp, an attempt count, a definition).
                    t = changed_tables(scratch, path)
                    unreported[t] = unreported.get(t, 0) + 1
                else:
                    missed += 1
                    log(f"  MISSED: {kind} of {run_id} byte {at} of {size}")
            finally:
                shutil.copyfile(scratch, path)  # the store must leave as it came
        failures += missed
        log(f"  {kind:16s} {args.flips} flips: {detected} detected, {harmless} in bytes that hold "
            f"nothing (content unchanged), {missed} missed"
            + (f"; {sum(unreported.values())} changed columns no report reads, undetected "
               f"({', '.join(f'{k}: {v}' for k, v in sorted(unreported.items()))})"
               if unreported else ""))
    os.remove(scratch)
    v = subprocess.run([args.wetsweep, "--db", db, "--wetsim", args.wetsim, "verify"],
                       capture_output=True, text=True, errors="replace")
    log("corruption: " + ("PASSED" if failures == 0 and v.returncode == 0 else "FAILED"))
    return 0 if failures == 0 and v.returncode == 0 else 1


# ---------------------------------------------------------------- a month in miniature

def month_spec(tau, every_seconds):
    # Down from the fluid and up again, long holds: 15% of the forcing time at the start, the
    # rest in 16 equal holds (8 down, 8 up).
    hold = 0.85 * tau / 16
    return {
        "model": {"phi": 0.70, "epsilon": 0.01, "L": 18},
        "preparation": {"seed": 1},
        "checkpoint": {"every_seconds": every_seconds},
        "output": {"snapshot_every": 100},
        "forcing": {"schedule": [
            {"schedule": "ramp", "start": 0.02, "stop": 0.004, "step": 0.002, "hold": hold,
             "initial_hold": 0.15 * tau},
            {"schedule": "ramp", "start": 0.006, "stop": 0.02, "step": 0.002, "hold": hold,
             "initial_hold": hold}]},
    }


def checkpoint_seconds(text):
    return [float(x) for x in re.findall(r"wetsim: checkpoint at step \d+ in \S+ \(([0-9.]+) s\)", text)]


def month(args):
    work = os.path.abspath(args.work)
    os.makedirs(work, exist_ok=True)
    ref, got = os.path.join(work, "straight"), os.path.join(work, "interrupted")
    # Both runs checkpoint every few seconds (--every), so that kills land between checkpoints;
    # the same spec, so the same run id and bits.
    spec = os.path.join(work, "month.json")
    json.dump(month_spec(args.tau, args.every), open(spec, "w"), indent=1)
    rng = random.Random(args.seed)
    log(f"month in miniature: {args.tau:g} tau at L = 18, seed {args.seed}, at least "
        f"{args.interruptions} interruptions (replay: fault_campaign.py month --seed {args.seed} "
        f"--interruptions {args.interruptions} --tau {args.tau:g})")

    t0 = time.time()
    straight = subprocess.Popen([args.wetsim, "run", spec, "--out", ref],
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    signals = {"TERM": 0, "KILL": 0, "USR1": 0}
    losses = []  # steps lost to each SIGKILL: reached (progress.json) minus where it resumed
    pending = None  # the step a killed session had reached, until the next one says where it resumes
    ckpt = []
    wall = 0.0
    cmd = [args.wetsim, "run", spec, "--out", got, "--progress-every", "0.2"]
    while True:
        start = time.time()
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        n = sum(signals.values())
        delay = rng.uniform(1.0, 2 * args.mean_gap - 1.0)
        sig = rng.choice(["TERM", "KILL", "USR1"])
        signalled = False
        try:
            proc.wait(timeout=delay if n < args.interruptions else None)
        except subprocess.TimeoutExpired:
            progress = os.path.join(got, "progress.json")
            reached = json.load(open(progress))["step"] if os.path.exists(progress) else 0
            proc.send_signal(getattr(signal, "SIG" + sig))
            proc.wait()
            signals[sig] += 1
            signalled = True
        err = proc.stderr.read()
        wall += time.time() - start
        ckpt += checkpoint_seconds(err)
        m = re.search(r"resuming \S+ from \S+ at step (\d+)", err)
        if pending is not None and m:
            losses.append(pending - int(m.group(1)))
            pending = None
        if proc.returncode == 0:
            break
        if proc.returncode not in (75, -9):
            log(f"wetsim exited {proc.returncode}: {err[-600:]}")
            return 1
        if signalled and sig == "KILL":
            pending = reached
        cmd = [args.wetsim, "run", "--resume", got, "--progress-every", "0.2"]
        log(f"  interruption {n + 1:3d} after {delay:5.1f} s: SIG{sig} (exit {proc.returncode})")
    straight.wait()
    ref_err = straight.stderr.read()
    if straight.returncode != 0:
        log(f"straight run exited {straight.returncode}: {ref_err[-600:]}")
        return 1
    why = compare_folders(ref, got)
    res = json.load(open(os.path.join(ref, "result.json")))
    dt = res["dt"]
    got_res = json.load(open(os.path.join(got, "result.json")))
    ref_wall = res["performance"]["wall_seconds"]  # wetsim's own count, over all its sessions
    log(f"straight run: {ref_wall:.0f} s wall, {res['steps_taken']} steps "
        f"({res['steps_taken'] * res['dt']:.0f} tau), "
        f"{os.path.getsize(os.path.join(ref, 'run.h5')) / 1e6:.1f} MB run.h5")
    log(f"interrupted run: {sum(signals.values())} interruptions ({signals['TERM']} SIGTERM, "
        f"{signals['KILL']} SIGKILL, {signals['USR1']} SIGUSR1), {wall:.0f} s wall in all sessions "
        f"(wetsim counts {got_res['performance']['wall_seconds']:.0f} s: the work kept, the work "
        f"lost to kills left out)")
    if losses:
        speed = res["steps_taken"] / ref_wall
        log(f"work lost to a SIGKILL (from the last progress.json, at most 0.2 s stale, back to the "
            f"checkpoint it resumed from): largest {max(losses)} steps = {max(losses) * dt:.1f} tau "
            f"= {max(losses) / speed:.1f} s of wall time at a checkpoint every {args.every:g} s; "
            f"mean {np.mean(losses) * dt:.1f} tau over {len(losses)} kills")
    if ckpt:
        log(f"checkpoints written by the interrupted run: {len(ckpt)}, mean {np.mean(ckpt):.4f} s, "
            f"max {max(ckpt):.4f} s; at the default interval (600 s) that is "
            f"{100 * np.mean(ckpt) / 600:.4f} % of the wall time")
    log("bit for bit: " + ("result.json and every run.h5 dataset equal" if not why else "NO: " + why))
    return 0 if not why else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("part", choices=["kill", "corrupt", "month"])
    ap.add_argument("--build", default="build")
    ap.add_argument("--work", required=True)
    ap.add_argument("--seed", type=int, default=int(time.time()) % 100000)
    ap.add_argument("--kills", type=int, default=20)
    ap.add_argument("--fresh", action="store_true", help="remove --work first")
    ap.add_argument("--scale", type=float, default=1.0, help="kill: the studies' durations times this")
    ap.add_argument("--backend", choices=["local", "slurm"], default="local",
                    help="kill: the campaign's backend (the reference always runs locally)")
    ap.add_argument("--round-limit", type=float,
                    help="kill: seconds a round may take before it is reported stuck, with what "
                         "it was doing (the processes, the store's status, the driver's stderr); "
                         "default 240 x --scale")
    ap.add_argument("--interruptions", type=int, default=50)
    ap.add_argument("--flips", type=int, default=50, help="corrupt: flips per file kind")
    ap.add_argument("--tau", type=float, default=1e5)
    ap.add_argument("--every", type=float, default=2.0, help="checkpoint interval of the interrupted run (s)")
    ap.add_argument("--mean-gap", type=float, default=8.0, help="mean seconds between interruptions")
    args = ap.parse_args()
    if args.round_limit is None:
        args.round_limit = 240 * args.scale
    if not args.round_limit > 0:
        ap.error(f"--round-limit {args.round_limit:g}: give a positive number of seconds")
    args.wetsim = os.path.abspath(os.path.join(args.build, "sim", "wetsim"))
    args.wetsweep = os.path.abspath(os.path.join(args.build, "sweep", "wetsweep"))
    if args.fresh and os.path.isdir(args.work):
        shutil.rmtree(args.work)
    for exe in (args.wetsim, args.wetsweep):
        if not os.access(exe, os.X_OK):
            sys.exit(f"fault_campaign.py: {exe}: not built (cmake --build {args.build})")
    return {"kill": kill_campaign, "corrupt": corrupt, "month": month}[args.part](args)


if __name__ == "__main__":
    sys.exit(main())
