#!/usr/bin/env bash
# The GUI's figures (issue 7, docs/gui.md): the live view's frames/s, the control loop's
# overruns while the live view runs, and the start-up time to a usable window. Runs the real
# window under Xvfb with `exobalance --measure-live`, on a fresh database each time:
#   1. simulation at 100 Hz control;
#   2. over CAN: exobalance-drive-sim (the four CiA 402 drives backed by MuJoCo) on Qt's
#      virtualcan, at 50 Hz (the shipped drive configuration, SYNC 20 ms) and at 100 Hz (the same
#      configuration with SYNC 10 ms).
# Prints one JSON line per run (prefixed with its name) and leaves them in $OUT (default
# build dir/measure_gui.jsonl).
#   scripts/measure_gui.sh [SECONDS]        BUILD_DIR=build-ui scripts/measure_gui.sh 30
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
seconds=${1:-30}
app="$BUILD_DIR/bin/exobalance"
sim="$BUILD_DIR/bin/exobalance-drive-sim"
for b in "$app" "$sim"; do
  if [ ! -x "$b" ]; then
    echo "measure_gui: $b is missing; build it (cmake --build $BUILD_DIR --target exobalance exobalance-drive-sim)" >&2
    exit 1
  fi
done
out=${OUT:-$BUILD_DIR/measure_gui.jsonl}
: >"$out"
work=$(mktemp -d)
sim_pid=
cleanup() {
  if [ -n "$sim_pid" ]; then kill "$sim_pid" 2>/dev/null || true; wait "$sim_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
export LP_NUM_THREADS=${LP_NUM_THREADS:-1}

# a free local TCP port for a virtualcan bus of its own
free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }

# run NAME ARGS...: one --measure-live run of the real window on a fresh database
run() {
  local name=$1
  shift
  rm -f "$work/db.sqlite" "$work/settings.ini"
  local line
  line=$(xvfb-run -a -s "-screen 0 1600x1000x24" "$app" --db "$work/db.sqlite" --settings "$work/settings.ini" \
    --measure-live "$seconds" "$@" 2>"$work/$name.err" | grep '^{' | tail -1 || true)
  if [ -z "$line" ]; then
    echo "measure_gui: $name printed no figures:" >&2
    cat "$work/$name.err" >&2
    return 1
  fi
  echo "$name $line" | tee -a "$out"
}

# CAN NAME HZ CONFIG: the drive simulator on its own virtualcan bus, then the GUI on it
can() {
  local name=$1 hz=$2 config=$3 port
  port=$(free_port)
  local interface="tcp://127.0.0.1:$port/can0"
  "$sim" --can-plugin virtualcan --can-interface "$interface" --config "$config" \
    --seconds $((seconds + 60)) >"$work/$name.sim" 2>&1 &
  sim_pid=$!
  for _ in $(seq 100); do grep -q '^ready' "$work/$name.sim" && break; sleep 0.1; done
  if ! grep -q '^ready' "$work/$name.sim"; then
    echo "measure_gui: exobalance-drive-sim did not come up:" >&2
    cat "$work/$name.sim" >&2
    return 1
  fi
  run "$name" --control-hz "$hz" --can-plugin virtualcan --can-interface "$interface" --hw-config "$config"
  kill "$sim_pid" 2>/dev/null || true
  wait "$sim_pid" 2>/dev/null || true
  sim_pid=
}

echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%Y-%m-%dT%H:%MZ), ${seconds} s per run"
run simulation_100hz --control-hz 100
shipped=resources/hw/exo_drives.json
can can_50hz 50 "$shipped"
sed 's/"sync_period_ms": *20/"sync_period_ms": 10/' "$shipped" >"$work/exo_drives_100hz.json"
grep -q '"sync_period_ms": 10' "$work/exo_drives_100hz.json"
can can_100hz 100 "$work/exo_drives_100hz.json"
echo "figures in $out"
