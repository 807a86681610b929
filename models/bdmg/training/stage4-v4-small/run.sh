#!/bin/bash
# Session 8: stage 4 on observation spec v4 with smaller pushes (F_r uniform in ±min(80 N, f_max)),
# from the shipped v3 policy (widened; value network reset). Code 194a8e2. Stopped at 4.58 M steps.
# Snapshot evaluations as in ../stage4-v4-force/run.sh.
cd "$(dirname "$0")/../../../.."
exobalance-cli train --stage 4 --init models/bdmg/bdmg.policy --heading-limit 0.4 --min-speed 0.4 \
  --interaction-max 80 --seed 82 --steps 8000000 --out models/bdmg/training/stage4-v4-small
