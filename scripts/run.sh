#!/usr/bin/env bash
# The main job (issue 20 §5): the demo patient's Test 2 (ten gait cycles, five 30-60 N
# interaction forces) under the optimal controller and under position control, stored in the
# clinic database like any session; a trial report of the two (PDF and CSV) and rendered frames
# of the optimal session; a summary to read in ten seconds. With a display, the GUI then starts
# on that database: the demo patient with these sessions in its history.
#
#   scripts/run.sh            # BUILD_DIR (default build), EXOBALANCE_DATA (default
#                             # $XDG_DATA_HOME/exobalance) and SEED (default 1) may be set
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
if [ ! -x "$BUILD_DIR/bin/exobalance-cli" ]; then
  scripts/setup.sh
fi
cli="$BUILD_DIR/bin/exobalance-cli"
gui="$BUILD_DIR/bin/exobalance"
data=${EXOBALANCE_DATA:-${XDG_DATA_HOME:-$HOME/.local/share}/exobalance}
db="$data/exobalance.db"
seed=${SEED:-1}
mkdir -p "$data"
have_display() { [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && [ -x "$gui" ]; }

# the demo patient (the GUI's first-start record) and the paper's protocols
if ! "$cli" patient show --db "$db" --code DEMO-001 >/dev/null 2>&1; then
  "$cli" patient add --db "$db" --code DEMO-001 --name "Demo Patient" --birth-year 1968 \
    --sex other --height-m 1.75 --weight-kg 75 \
    --diagnosis "demonstration record (not a real person)" >/dev/null
fi
for p in resources/protocols/*.json; do
  "$cli" protocol import --db "$db" --file "$p" >/dev/null 2>&1 || true  # already there: kept
done

out="$data/demo-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$out"
echo "Running the demo patient's Test 2 (10 gait cycles, seed $seed) under optimal and position control..."
run_session() {  # controller, extra options...
  local c=$1
  shift
  LP_NUM_THREADS=1 "$cli" session run --db "$db" --patient DEMO-001 --protocol "Test 2" \
    --controller "$c" --cycles 10 --seed "$seed" --notes "scripts/run.sh demo" --json "$@" \
    >"$out/session-$c.json" 2>"$out/session-$c.log"
}
ran=()
for c in optimal position; do
  extra=()
  [ "$c" = optimal ] && extra=(--frames "$out/frames-optimal")
  if run_session "$c" "${extra[@]}"; then
    ran+=("$c")
  else
    rm -f "$out/session-$c.json"  # the log says why it did not run
  fi
done
if [ ${#ran[@]} -eq 0 ]; then
  echo "No session ran:" >&2
  cat "$out"/session-*.log >&2
  exit 1
fi
ids=$(for c in "${ran[@]}"; do
  python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["session_id"])' "$out/session-$c.json"
done | paste -sd, -)
if ! "$cli" report --db "$db" --sessions "$ids" --title "ExoBalance demo: Test 2, ${ran[*]}" \
  --pdf "$out/trial-report.pdf" --csv "$out/trial-report.csv" >"$out/report.txt" 2>&1; then
  cat "$out/report.txt" >&2
  exit 1
fi

python3 - "$out" <<'EOF'
import json, os, sys
out = sys.argv[1]
print()
print(f"{'controller':<11}{'outcome':<22}{'distance':>10}{'Table 11 100%':>15}{'peak force':>12}"
      f"{'DTW hips R/L':>16}{'DTW knees R/L':>16}")
fell = []
for c in ("optimal", "position"):
    path = os.path.join(out, f"session-{c}.json")
    if not os.path.exists(path):
        log = open(os.path.join(out, f"session-{c}.log")).read().strip().splitlines()
        print(f"{c:<11}did not run: {log[-1] if log else 'no message'}")
        continue
    j = json.load(open(path))
    m = {k: v["value"] for k, v in j["metrics"].items()}
    outcome = j["status"] if j["status"] != "fell" else f"FELL after {j['seconds']:.1f} s"
    if j["status"] == "fell":
        fell.append((c, j["seconds"]))
    print(f"{c:<11}{outcome:<22}{m['distance']:>8.2f} m{m['support_pct_100']:>13.1f} %"
          f"{m['peak_force']:>10.0f} N{m['dtw_right_hip']:>8.1f}/{m['dtw_left_hip']:<7.1f}"
          f"{m['dtw_right_knee']:>8.1f}/{m['dtw_left_knee']:<7.1f}")
print("(DTW: rad summed along the warping path, whole session; Table 11: share of samples with the"
      " CoP inside the support domain)")
print()
if not fell:
    print("No controller that ran fell in this run.")
for c, t in fell:
    print(f"{c} fell after {t:.1f} s under the perturbations of Test 2 (see its session events:"
          " exobalance-cli session show).")
print("Both controllers drive the same simulated wearer: the BDMG model of the wearer's own"
      " joints, with the wearer's own hip and knee torque (strength 100 %) on the shared ones.")
EOF
frames=$( (ls "$out/frames-optimal" 2>/dev/null || true) | wc -l)
echo
echo "database:      $db  (sessions $ids)"
echo "trial report:  $out/trial-report.pdf"
echo "               $out/trial-report.csv"
echo "frames:        $out/frames-optimal/ ($frames PNG files of the optimal session)"
echo "sessions:      $out/session-*.json (as 'session run --json' prints them), *.log"
if have_display; then
  echo "Starting the GUI: patient DEMO-001 has these sessions in its history."
  exec "$gui" --db "$db"
fi
