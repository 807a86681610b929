#!/usr/bin/env bash
# Trains the BDMG through the four curriculum stages (paper §2.4, Table 10), each stage from the
# previous stage's final state, resuming wherever an earlier run stopped. Safe to interrupt
# (Ctrl-C saves a checkpoint) and to run again.
# Usage: scripts/train_curriculum.sh [RUN_DIR]      (default runs/curriculum)
# Env: STEPS_1..STEPS_4 override the per-stage budgets (default: the paper's, Table 10).
set -euo pipefail
cd "$(dirname "$0")/.."
run=${1:-runs/curriculum}
cli=build/bin/exobalance-cli
[ -x "$cli" ] || scripts/setup.sh
mkdir -p "$run"
for stage in 1 2 3 4; do
  dir="$run/stage$stage"
  budget_var="STEPS_$stage"
  budget=${!budget_var:-}
  steps_arg=()
  [ -n "$budget" ] && steps_arg=(--steps "$budget")
  if [ -f "$dir/final.policy" ]; then
    echo "stage $stage: done ($dir/final.policy)"
    continue
  elif [ -f "$dir/checkpoint_latest.ckpt" ]; then
    "$cli" train --stage "$stage" --resume "$dir/checkpoint_latest.ckpt" --out "$dir" "${steps_arg[@]}"
  elif [ "$stage" -eq 1 ]; then
    "$cli" train --stage 1 --out "$dir" --seed 1 "${steps_arg[@]}"
  else
    "$cli" train --stage "$stage" --init "$run/stage$((stage - 1))/checkpoint_latest.ckpt" \
      --out "$dir" --seed "$stage" "${steps_arg[@]}"
  fi
  # an interrupted stage has no final.policy: stop here, the next run resumes it
  [ -f "$dir/final.policy" ] || exit 130
done
