#!/bin/bash
# Session 8: stage 4 continued on observation spec v4 (the signed strap force appended), from
# the shipped v3 policy (widened: zero weights on the two new inputs; value network reset).
# Code ed44e6e. Snapshot evaluations (snapshot_evaluations.log) by a loop that, every 10 min,
# ran `evaluate --controller bdmg --model SNAP --episodes 10 --seconds 20 --seed 7` and the
# 32-phase 40 N compliance trials at 2.0 and 2.5 s (`--compliance-phases 32 --compliance-at T`).
cd "$(dirname "$0")/../../../.."
exobalance-cli train --stage 4 --init models/bdmg/bdmg.policy --heading-limit 0.4 --min-speed 0.4 \
  --seed 81 --steps 12000000 --out models/bdmg/training/stage4-v4-force
