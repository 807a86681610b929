#!/usr/bin/env bash
# session 4 experiment: the four stages from scratch within the paper's 15.1 M steps, with the
# seam fix, the adaptive assist from stage 1 and the training course in stages 3-4
set -euo pipefail
cd /work/main
cli=build-native/bin/exobalance-cli
r=runs/budget15
mkdir -p $r
$cli train --stage 1 --seed 21 --assist-adaptive 0.6 --out $r/stage1
$cli train --stage 2 --seed 22 --init $r/stage1/checkpoint_latest.ckpt --assist-adaptive 0.3 --out $r/stage2
$cli train --stage 3 --seed 23 --init $r/stage2/checkpoint_latest.ckpt --assist-adaptive 0.1 --heading-limit 0.4 --min-speed 0.4 --out $r/stage3
$cli train --stage 4 --seed 24 --init $r/stage3/checkpoint_latest.ckpt --assist-adaptive 0.05 --heading-limit 0.4 --min-speed 0.4 --out $r/stage4
