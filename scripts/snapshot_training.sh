#!/usr/bin/env bash
# Copies what must outlive a training session into models/bdmg/training/: per stage the log, the
# reward plot, the latest checkpoint and the stage's final (or latest) policy, and the combined
# reward plot. scripts/train_curriculum.sh resumes a stage from RUN_DIR/<stage>/checkpoint_latest.ckpt.
# Usage: scripts/snapshot_training.sh [RUN_DIR]   (default runs/curriculum)
set -euo pipefail
cd "$(dirname "$0")/.."
run=${1:-runs/curriculum}
dest=models/bdmg/training
mkdir -p "$dest"
for dir in "$run"/stage*; do
  [ -d "$dir" ] || continue
  stage=$(basename "$dir")
  mkdir -p "$dest/$stage"
  for f in train.csv reward.png checkpoint_latest.ckpt final.policy policy_latest.policy; do
    [ -f "$dir/$f" ] && cp "$dir/$f" "$dest/$stage/$f"
  done
  # a finished stage's latest policy equals its final one: keep one copy
  [ -f "$dest/$stage/final.policy" ] && rm -f "$dest/$stage/policy_latest.policy"
done
[ -f "$run/train.log" ] && cp "$run/train.log" "$dest/train.log"
echo "snapshot in $dest"
