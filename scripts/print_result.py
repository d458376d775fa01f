#!/usr/bin/env python3
"""Prints a run's forcing steps and critical forces from result.json, beside the paper's
values for phi = 0.7, eps = 0.01, L = 18 (Rahbari et al., PRE 82, 061305: F_s ~ 8.7e-3,
F_f ~ 0.013). The members are those of docs/reference/run_folder_documents.md; a file of
format 1 (no "format" member) kept the last verdict in "final_state" instead of "outcome"."""
import json
import sys

PAPER = {"F_s": 8.7e-3, "F_f": 0.013}

r = json.load(open(sys.argv[1]))
outcome = r.get("outcome", r.get("final_state"))
print(f"status {r['status']}, outcome {outcome}, N = {r['n_disks']}, phi = {r['phi_actual']:.4f}, dt = {r['dt']}, "
      f"{r['integrator']}, {r['performance']['particle_steps_per_second']:.3g} particle-steps/s")
print(f"{'F_e':>8} {'<dvy>':>8} {'harmonic':>9} {'ruptures/disk/tau':>17}  state")
for s in r.get("steps", []):
    dvy = s["dvy"] if s["dvy"] is not None else float("nan")
    h = s["dvy_harmonic"] if s["dvy_harmonic"] is not None else float("nan")
    print(f"{s['F_e']:8.4f} {dvy:8.4f} {h:9.4f} {s['rupture_rate_per_disk']:17.5f}  {s['state']}")
spec = json.load(open(sys.argv[1].replace("result.json", "spec.json")))
L, eps = spec["model"]["L"], spec["model"]["epsilon"]
critical = {k: c for k, c in (r.get("critical") or {}).items() if c is not None}
for name, c in critical.items():
    print(f"{name} = {c['estimate']:.5g} (bracket {c['low']:.5g} .. {c['high']:.5g}), "
          f"{name} L/(8 eps) = {c['estimate'] * L / (8 * eps):.3f}; "
          f"paper at phi 0.7, eps 0.01, L 18: {PAPER[name]:.3g}")
if not critical:
    print("no transition found in this run")
