#!/bin/bash
# The training-speed change's learning check (docs/decisions/trpo-update-speed.md): stage 4 from
# the shipped policy of session 11 (stage4-speed iteration 527), three seeds, with the update as
# it was (one thread, FVPs on 20 % of the batch) and as it is (two threads, 10 %); 120 000 steps
# each. reward_before_after.png overlays the six reward curves.
cd "$(dirname "$0")/../../.."
for seed in 5 6 7; do
  build/bin/exobalance-lab train --stage 4 --init models/bdmg/training/stage4-speed/iteration527.policy --steps 120000 \
    --seed $seed --update-threads 1 --fvp-fraction 0.2 --out runs/speed/before_s$seed --profile
  build/bin/exobalance-lab train --stage 4 --init models/bdmg/training/stage4-speed/iteration527.policy --steps 120000 \
    --seed $seed --out runs/speed/after_s$seed --profile
done
build/bin/exobalance-lab plot-training --overlay --out docs/decisions/trpo-update-speed/reward_before_after.png \
  runs/speed/{before,after}_s{5,6,7}/train.csv
