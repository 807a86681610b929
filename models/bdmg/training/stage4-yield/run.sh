#!/bin/bash
# Session 9: stage 4 with the yield reward (--yield-shaping 20: +1 per 20 N the force drops in a
# step), small pushes (±80 N), from stage4-v4-small's last checkpoint (value network kept).
# Code 6cfef87. Snapshot evaluations every 10 min as in ../stage4-v4-force/run.sh.
cd "$(dirname "$0")/../../../.."
exobalance-cli train --stage 4 --init runs/stage4-v4-small/checkpoint_latest.ckpt --heading-limit 0.4 --min-speed 0.4 \
  --interaction-max 80 --yield-shaping 20 --seed 91 --steps 8000000 --out runs/stage4-yield
# resumed at 8.0 M steps (session 9, same options), until 16 M
exobalance-cli train --stage 4 --resume runs/stage4-yield/checkpoint_latest.ckpt --heading-limit 0.4 --min-speed 0.4 \
  --interaction-max 80 --yield-shaping 20 --steps 16000000 --out runs/stage4-yield
