#!/usr/bin/env bash
# Collects the abnormal command recognizer's training data (models/recognizer/MODEL_CARD.md,
# "Reproduce"): 82 000 transitions, the stage-3 policy in stage 3's world (balance set) and the
# shipped BDMG as the stage-4 and evaluation source (balance and compliance sets), four
# collection runs in a fixed order (the held-out split hashes run ids), then trains and
# measures the recognizer on them. Deterministic for given policy files.
# Usage: scripts/recognizer_data.sh OUT_DIR [--train]
#   OUT_DIR/process.db            the training data (created; an existing file is refused)
#   OUT_DIR/policies/stage{3,4}/final.policy   the policies used (copies)
#   --train: recognizer train --out OUT_DIR/recognizer, then evaluate there
# Env: CLI (default build/bin/exobalance-lab, which runs the research commands),
#      BDMG (default models/bdmg/bdmg.policy),
#      STAGE3 (default models/bdmg/training/stage3-seam/final.policy).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: scripts/recognizer_data.sh OUT_DIR [--train]}
train=${2:-}
CLI=${CLI:-build/bin/exobalance-lab}
bdmg=${BDMG:-models/bdmg/bdmg.policy}
stage3=${STAGE3:-models/bdmg/training/stage3-seam/final.policy}
db=$out/process.db
if [ -e "$db" ]; then
  echo "$db exists: a second collection would add runs with new ids and change the split" >&2
  exit 2
fi
mkdir -p "$out/policies/stage3" "$out/policies/stage4"
cp "$stage3" "$out/policies/stage3/final.policy"
cp "$bdmg" "$out/policies/stage4/final.policy"
runs=$out/policies
for seed in 1 3; do
  "$CLI" dataset collect --db "$db" --runs "$runs" --sources 3 --seed "$seed" \
    --balance 0,0,8000,0,0 --compliance 0,0
done
for seed in 2 4; do
  "$CLI" dataset collect --db "$db" --runs "$runs" --sources 4,eval \
    --eval-policy "$runs/stage4/final.policy" --seed "$seed" \
    --balance 0,0,0,12000,6000 --compliance 15000,6000
done
"$CLI" dataset summary --db "$db"
if [ "$train" = "--train" ]; then
  "$CLI" recognizer train --db "$db" --out "$out/recognizer" --epochs 50 --seed 1 --split-seed 1
  "$CLI" recognizer evaluate --db "$db" --models "$out/recognizer" --json
fi
