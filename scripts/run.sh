#!/usr/bin/env bash
# The main job on a new machine: set up if needed, then the GUI in simulation mode with a demo
# patient; with no display, a headless demo session that prints its metrics and the paths of
# the files it wrote.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
if [ ! -x "$BUILD_DIR/bin/exobalance-cli" ]; then
  scripts/setup.sh
fi
data=${EXOBALANCE_DATA:-$HOME/.local/share/exobalance}
mkdir -p "$data"
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && [ -x "$BUILD_DIR/bin/exobalance" ]; then
  exec "$BUILD_DIR/bin/exobalance" --db "$data/exobalance.db"
fi
echo "No display: running a headless demo session (position control, Experiment 1 protocol)."
out="$data/demo-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$out"
cli="$BUILD_DIR/bin/exobalance-cli"
if "$cli" help 2>/dev/null | grep -q "session run"; then
  "$cli" patient add --db "$data/exobalance.db" --code DEMO --name "Demo Patient" --birth-year 1970 \
    --sex other --height-m 1.75 --weight-kg 75 >/dev/null 2>&1 || true
  "$cli" session run --db "$data/exobalance.db" --patient DEMO --controller position \
    --protocol resources/protocols/experiment1.json --seconds 10 --json | tee "$out/session.json"
  echo "database: $data/exobalance.db"
fi
LP_NUM_THREADS=1 "$cli" simulate --controller position --protocol resources/protocols/experiment1.json \
  --seconds 10 --frames "$out/frames" --json | tee "$out/metrics.json"
echo "metrics: $out/metrics.json"
echo "frames:  $out/frames/ ($(ls "$out/frames" | wc -l) PNG files)"
