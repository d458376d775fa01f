#!/usr/bin/env bash
# Validation of issue 2: ramp down at phi = 0.7, eps = 0.01, L = 18 (1000 tau at F_e = 0.02,
# then steps of 0.0005 held 300 tau, down to 0.004), 5 seeds, two at a time; prints each F_s
# and F_s L / (8 eps) as mean +- standard error. The paper has 1.96; accepted: 1.6 .. 2.4.
# Usage: studies/time_step/validate_fs_L18.sh [SEEDS] [JOBS] [INTEGRATOR]   (about 1 min per seed)
set -euo pipefail
cd "$(dirname "$0")/../.."
seeds=${1:-5}
jobs=${2:-2}
integrator=${3:-verlet}
out=runs/validate_fs_L18_$integrator
mkdir -p "$out"
for s in $(seq 1 "$seeds"); do
  python3 - "$s" "$integrator" > "$out/spec_$s.json" <<'PY'
import json, sys
spec = json.load(open("specs/ramp_down_L18.json"))
spec["preparation"]["seed"] = int(sys.argv[1])
spec["numerics"] = {"integrator": sys.argv[2]}
print(json.dumps(spec, indent=2))
PY
done
seq 1 "$seeds" | xargs -P "$jobs" -I{} sh -c "
  if [ -f $out/seed_{}/result.json ]; then exit 0; fi
  if [ -f $out/seed_{}/checkpoint.bin ]; then build/sim/wetsim run --resume $out/seed_{} --quiet
  else rm -rf $out/seed_{}; build/sim/wetsim run $out/spec_{}.json --out $out/seed_{} --quiet; fi"
python3 - "$out" "$seeds" <<'PY'
import json, math, sys
out, n = sys.argv[1], int(sys.argv[2])
vals = []
for s in range(1, n + 1):
    r = json.load(open(f"{out}/seed_{s}/result.json"))
    c = r["critical"].get("F_s")
    if c is None:
        print(f"seed {s}: no transition"); continue
    x = c["estimate"] * 18 / (8 * 0.01)
    vals.append(x)
    print(f"seed {s}: F_s = {c['estimate']:.5f} ({c['low']:.4f} .. {c['high']:.4f}), "
          f"F_s L/(8 eps) = {x:.3f}, {r['performance']['particle_steps_per_second']:.3g} p-steps/s")
m = sum(vals) / len(vals)
se = math.sqrt(sum((v - m) ** 2 for v in vals) / (len(vals) - 1) / len(vals)) if len(vals) > 1 else float("nan")
print(f"F_s L/(8 eps) = {m:.3f} +- {se:.3f} (n = {len(vals)}); paper 1.96; accepted 1.6 .. 2.4: "
      f"{'PASS' if 1.6 <= m <= 2.4 else 'FAIL'}")
PY
