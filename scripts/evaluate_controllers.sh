#!/usr/bin/env bash
# The fair comparison's figures (issue 25), rerunnable: every controller with the same wearer
# (the shipped BDMG's 26 joints plus its own hip and knee torque), seed 7.
#   flat ground: 20 episodes x 20 s          -> falls, b information, Table 11 (CoP), tracking
#   Experiment 1 / 2: 200 episodes x 10 s    -> falls, peak strap force, exceedances of 205 N
#
#   scripts/evaluate_controllers.sh [OUT_DIR]      (default runs/evaluate_controllers)
# Environment: EXO_LAB (default build/bin/exobalance-lab, else build/bin/exobalance-cli),
# EPISODES_PROTOCOL (default 200), CONTROLLERS (default "position admittance bdmg optimal").
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=${1:-$ROOT/runs/evaluate_controllers}
mkdir -p "$OUT"
LAB=${EXO_LAB:-}
if [[ -z "$LAB" ]]; then
  for c in "$ROOT/build/bin/exobalance-lab" "$ROOT/build/bin/exobalance-cli"; do
    [[ -x "$c" ]] && { LAB=$c; break; }
  done
fi
N=${EPISODES_PROTOCOL:-200}
read -r -a CONTROLLERS <<< "${CONTROLLERS:-position admittance bdmg optimal}"
for c in "${CONTROLLERS[@]}"; do
  "$LAB" evaluate --controller "$c" --episodes 20 --seconds 20 --seed 7 --compliance-phases 1 --json \
    > "$OUT/flat_$c.json"
  for e in experiment1 experiment2; do
    "$LAB" evaluate --controller "$c" --protocol "$ROOT/resources/protocols/$e.json" --episodes "$N" \
      --seconds 10 --seed 7 --compliance-phases 1 --json > "$OUT/${e}_$c.json"
  done
done
python3 - "$OUT" "${CONTROLLERS[@]}" <<'PY'
import json, sys, os
out = sys.argv[1]
print(f"{'controller':<11} {'flat falls':>10} {'CoP 100%':>9} {'b0 walk':>8} {'b0 falls':>9} "
      f"{'Exp1 falls':>10} {'Exp2 falls':>10} {'Exp2 peak med/p90/max N':>24} {'Exp2 >205 N':>11}")
for c in sys.argv[2:]:
    f = json.load(open(os.path.join(out, f"flat_{c}.json")))
    e1 = json.load(open(os.path.join(out, f"experiment1_{c}.json")))
    e2 = json.load(open(os.path.join(out, f"experiment2_{c}.json")))
    b = f["b_information"]
    pk = e2["protocol"]["peak_force_n"]
    fmt = lambda x: "-" if x is None else f"{x:.1f}"
    print(f"{c:<11} {f['fall_rate']*f['episodes']:>10.0f} {f['zmp_support_pct']['100']:>9.1f} "
          f"{fmt(b['b0_share_upright_pct']):>8} {fmt(b['falls_with_b0_in_last_second_pct']):>9} "
          f"{e1['fall_rate']*e1['episodes']:>10.0f} {e2['fall_rate']*e2['episodes']:>10.0f} "
          f"{pk['median']:>8.0f}/{pk['p90']:.0f}/{pk['max']:.0f} {e2['protocol']['episodes_above_205_n']:>11}")
PY
