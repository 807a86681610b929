#!/bin/bash
# Session 10: stage 4 with the drives' speed limit as a termination (--speed-limit 8), otherwise
# the options of stage4-yield, from the session-9 policy (stage4-yield iteration 1229, a policy
# file: the value network starts afresh). Code 0da0813. Snapshot evaluations every 8 min
# (snapshot_evaluations.log).
cd "$(dirname "$0")/../../../.."
exobalance-cli train --stage 4 --init models/bdmg/training/stage4-yield/iteration1229.policy --heading-limit 0.4 --min-speed 0.4 \
  --interaction-max 80 --yield-shaping 20 --speed-limit 8 --seed 101 --steps 6000000 --out runs/stage4-speed
