#!/usr/bin/env bash
# Trains the BDMG's chain as models/bdmg/curriculum.json describes it: each stage from the policy
# the one before shipped, with the options listed there, resuming wherever an earlier run stopped
# (a checkpoint carries its options, so a resume needs none). Safe to interrupt (Ctrl-C saves a
# checkpoint) and to run again.
# Usage: scripts/train_curriculum.sh [RUN_DIR] [CURRICULUM]
#        (defaults runs/curriculum, models/bdmg/curriculum.json)
# A stage starts from its "init" in the repository; to chain freshly trained stages instead, set
# CHAIN=1 (stage k then starts from RUN_DIR/<stage k-1>/final.policy).
set -euo pipefail
cd "$(dirname "$0")/.."
run=${1:-runs/curriculum}
curriculum=${2:-models/bdmg/curriculum.json}
lab=build/bin/exobalance-lab
[ -x "$lab" ] || lab=build/bin/exobalance-cli
[ -x "$lab" ] || { scripts/setup.sh; lab=build/bin/exobalance-lab; }
mkdir -p "$run"
previous=""
while IFS=$'\t' read -r name init options; do
  dir="$run/$name"
  [ "${CHAIN:-0}" = 1 ] && [ -n "$previous" ] && init="$run/$previous/final.policy"
  previous=$name
  if [ -f "$dir/final.policy" ]; then
    echo "$name: done ($dir/final.policy)"
    continue
  elif [ -f "$dir/checkpoint_latest.ckpt" ]; then
    "$lab" train --resume "$dir/checkpoint_latest.ckpt"
  else
    # shellcheck disable=SC2086  # options are "--name value" words from the curriculum file
    "$lab" train --init "$init" --out "$dir" $options
  fi
  # an interrupted stage has no final.policy: stop here, the next run resumes it
  [ -f "$dir/final.policy" ] || exit 130
done < <(python3 - "$curriculum" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
if c.get("format") != 1:
    sys.exit(f"{sys.argv[1]}: format {c.get('format')}, supported 1")
for s in c["stages"]:
    opts = " ".join(f"--{k} {v}" for k, v in s["options"].items())
    print(f"{s['name']}\t{s['init']}\t{opts}")
PY
)
