#!/usr/bin/env python3
"""Packed against unpacked on a one-node Slurm: what each costs in allocations.

Starts a one-node cluster of its own (scripts/slurm_cluster.sh, ports 6837/6838, so that it
runs beside the test suite's), then launches each study twice on it into fresh stores: as
array tasks (one per run) and packed (--slurm-pack CPUS, pilots in allocations). For each it
prints the wall time, the jobs Slurm ran, and the packing efficiency: the core-seconds the
runs' workers lived over the core-seconds the allocations held. Both are timed by the batch
scripts' own lines: an array task holds one CPU from "allocation N ... started at" to "wetsim
exited", and its worker lives as long; a packed allocation holds its CPUs from "started at" to
"pilots ended", and its runs' workers are summed by the pilots (their records'
busy_core_seconds). Slurm's job-completion records give the held sums to the second, as a
check. On a cluster that allocates whole nodes, an array task of one thread holds every core
of its node: the last column prices the same tasks on whole nodes of this machine's cores.

    /usr/bin/python3 studies/scale/pack_efficiency.py [--out DIR] [--cpus 2] [STUDY.json ...]
    (default: studies/demo.json studies/paper_figures/fig3_bisection.json)
"""
import argparse
import datetime
import glob
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def jobcomp_records(path):
    """Job-completion lines as dicts (key=value words)."""
    if not os.path.exists(path):
        return []
    out = []
    for line in open(path):
        kv = dict(w.split("=", 1) for w in line.split() if "=" in w)
        if "JobId" in kv:
            out.append(kv)
    return out


def seconds(stamp):
    return datetime.datetime.fromisoformat(stamp).timestamp()


def allocation_seconds(runs_folder, packed):
    """Core-seconds held and core-seconds the workers lived, from the batch scripts' time
    stamps and the pilots' records: (held, busy, allocations)."""
    held, busy, n = 0.0, 0.0, 0
    if packed:
        for log in glob.glob(os.path.join(runs_folder, "slurm/pool/logs/*.log")):
            text = open(log).read()
            starts = re.findall(r"allocation \S+ on \S+ started at ([0-9.]+)", text)
            ends = re.findall(r"pilots ended \(\S+\) at ([0-9.]+)", text)
            cpus = re.findall(r"pilot \S+ on \S+: (\d+) CPUs", text)
            for s, e in zip(starts, ends):
                held += int(cpus[0]) * (float(e) - float(s))
                n += 1
        for rec in glob.glob(os.path.join(runs_folder, "slurm/pool/pilots/*.json")):
            busy += json.load(open(rec))["busy_core_seconds"]
    else:
        for log in glob.glob(os.path.join(runs_folder, "????????????????/worker.log")):
            text = open(log).read()
            starts = re.findall(r"allocation \S+ on \S+ started at ([0-9.]+)", text)
            ends = re.findall(r"wetsim exited \S+ at ([0-9.]+)", text)
            for s, e in zip(starts, ends):
                held += float(e) - float(s)  # one CPU per task: numerics.threads = 1
                n += 1
        busy = held  # the task's worker lives as long as the task, to the batch shell's lines
    return held, busy, n


def run_count(sweep, db, name):
    rows = json.loads(subprocess.run([sweep, "--db", db, "results", name, "--runs-table", "--json"],
                                     check=True, capture_output=True, text=True).stdout)
    return len(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("studies", nargs="*",
                    default=["studies/demo.json", "studies/paper_figures/fig3_bisection.json"])
    ap.add_argument("--out", default="runs/pack-efficiency")
    ap.add_argument("--cpus", type=int, default=2, help="CPUs of a packed allocation")
    ap.add_argument("--build", default="build")
    a = ap.parse_args()
    os.chdir(ROOT)
    out = os.path.abspath(a.out)
    sweep = os.path.abspath(os.path.join(a.build, "sweep/wetsweep"))
    subprocess.run(["rm", "-rf", out], check=True)
    os.makedirs(out)
    cluster = os.path.join(out, "slurm")
    env = dict(os.environ, SLURM_CLUSTER_PORT="6837", SLURM_CONF=os.path.join(cluster, "slurm.conf"))
    subprocess.run(["bash", "scripts/slurm_cluster.sh", "start", cluster], check=True, env=env)
    os.environ["SLURM_CONF"] = env["SLURM_CONF"]
    jobcomp = os.path.join(cluster, "log/jobcomp.txt")
    rows = []
    try:
        for study in a.studies:
            name = json.load(open(study))["name"]
            for mode in ("unpacked", "packed"):
                db = os.path.join(out, mode, name, "wetsweep.sqlite")
                before = {r["JobId"] for r in jobcomp_records(jobcomp)}
                cmd = [sweep, "--db", db, "--backend", "slurm", "--poll-seconds", "2"]
                if mode == "packed":
                    cmd += ["--slurm-pack", str(a.cpus)]
                t0 = time.time()
                with open(os.path.join(out, f"{name}.{mode}.log"), "w") as log:
                    rc = subprocess.run(cmd + ["launch", study], stdout=log, stderr=log).returncode
                wall = time.time() - t0
                if rc != 0:
                    sys.exit(f"{name} {mode}: wetsweep exited {rc} (see {out}/{name}.{mode}.log)")
                # The driver is done when the runs are; a pilot waits idle_seconds for more work
                # before its allocation ends: that tail is part of what was held.
                deadline = time.time() + 600
                while time.time() < deadline and subprocess.run(
                        ["squeue", "-h", "-o", "%i"], capture_output=True, text=True).stdout.strip():
                    time.sleep(1)
                time.sleep(3)  # the last jobs' completion records
                jobs = [r for r in jobcomp_records(jobcomp) if r["JobId"] not in before]
                held_jobcomp = sum((seconds(r["EndTime"]) - seconds(r["StartTime"])) *
                                   int(r["ProcCnt"]) for r in jobs)
                runs = run_count(sweep, db, name)
                held, busy, _ = allocation_seconds(db + ".runs", mode == "packed")
                whole_nodes = held * (os.cpu_count() if mode == "unpacked" else 1)
                rows.append((name, mode, runs, len(jobs), wall, busy, held, held_jobcomp,
                             whole_nodes))
                print(f"{name:15s} {mode:8s} {runs:3d} runs  {len(jobs):3d} Slurm jobs  "
                      f"{wall:7.1f} s wall  workers {busy:8.1f} core-s  held {held:8.1f} core-s "
                      f"(jobcomp {held_jobcomp:6.0f})  efficiency {100 * busy / held:5.1f} %  "
                      f"on whole nodes {100 * busy / whole_nodes:5.1f} %", flush=True)
    finally:
        subprocess.run(["bash", "scripts/slurm_cluster.sh", "stop", cluster], env=env)
    print(f"\n| study | mode | runs | Slurm jobs | wall (s) | worker core-s | held core-s "
          f"(jobcomp) | efficiency | on whole {os.cpu_count()}-core nodes |\n"
          "|---|---|---|---|---|---|---|---|---|")
    for name, mode, runs, jobs, wall, busy, held, jobcomp, whole in rows:
        print(f"| {name} | {mode} | {runs} | {jobs} | {wall:.1f} | {busy:.1f} | {held:.1f} "
              f"({jobcomp:.0f}) | {100 * busy / held:.1f} % | {100 * busy / whole:.1f} % |")


if __name__ == "__main__":
    main()
