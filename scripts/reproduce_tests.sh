#!/usr/bin/env bash
# Reproduces the paper's Test 1 and Test 2 (Qin et al. 2025, §6.2, Table 11, Figure 14) in
# simulation: every available controller (position and admittance; bdmg and optimal when
# exobalance-cli knows them and their model exists), three trials each with seeds 1, 2, 3, for a
# demo patient, into one database; then one trial report (PDF + CSV) per test and condition into
# reports/.
#
#   scripts/reproduce_tests.sh [DB]        (default: reports/reproduce_tests.db)
#
# Conditions: without body-weight support ("bws0", the paper's setting) and with 30 % of the
# body weight carried by a harness at the pelvis ("bws30"), each labelled in the session notes
# and in its report's name. An existing DB is reused (the demo patient and the protocols are
# added only when missing); the reports cover the sessions of this run.
#
# Test 1 draws nothing at random and the simulation is deterministic: its three seeded trials
# are identical (sd 0). Test 2 draws its five forces (time, segment, 30-60 N) from the seed.
#
# Environment: EXO_CLI (default: build/bin/exobalance-cli, else the newest build*/bin one).
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT="$ROOT/reports"
mkdir -p "$OUT"
DB=${1:-$OUT/reproduce_tests.db}

CLI=${EXO_CLI:-}
if [[ -z "$CLI" ]]; then
  if [[ -x "$ROOT/build/bin/exobalance-cli" ]]; then
    CLI="$ROOT/build/bin/exobalance-cli"
  else
    CLI=$(ls -t "$ROOT"/build*/bin/exobalance-cli 2>/dev/null | head -n1 || true)
  fi
fi
if [[ -z "$CLI" || ! -x "$CLI" ]]; then
  echo "reproduce_tests: exobalance-cli not found; build it (cmake --build build --target exobalance-cli) or set EXO_CLI" >&2
  exit 2
fi
echo "using $CLI, database $DB"

# --- controllers: those the CLI knows and can build (a model must exist for bdmg / optimal) ---
CONTROLLERS=(position admittance)
for c in bdmg optimal; do
  if "$CLI" simulate --controller "$c" --seconds 0.1 >/dev/null 2>&1; then
    CONTROLLERS+=("$c")
  else
    echo "controller $c: not available (unknown to this CLI or no trained model) - skipped"
  fi
done
echo "controllers: ${CONTROLLERS[*]}"

# --- demo patient and the two protocols ---
if ! "$CLI" patient list --db "$DB" --json 2>/dev/null | grep -q '"code":"DEMO01"'; then
  "$CLI" patient add --db "$DB" --code DEMO01 --name "Demo subject (simulation)" --birth-year 1990 \
    --sex male --height-m 1.70 --weight-kg 70 --diagnosis "healthy adult, as the paper's subjects" \
    --notes "simulated wearer: the MuJoCo human model of resources/model" --by reproduce_tests.sh
fi
for p in test1 test2; do
  name=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['name'])" \
    "$ROOT/resources/protocols/$p.json")
  if ! "$CLI" protocol list --db "$DB" --json | grep -q "\"name\":\"$name\""; then
    "$CLI" protocol import --db "$DB" --file "$ROOT/resources/protocols/$p.json" --by reproduce_tests.sh
  fi
done

# --- sessions ---
run() {  # test protocol length bws label controller seed -> prints the session id
  local test=$1 protocol=$2 length=$3 bws=$4 label=$5 controller=$6 seed=$7
  local json
  # shellcheck disable=SC2086
  json=$("$CLI" session run --db "$DB" --patient DEMO01 --protocol "$protocol" \
    --controller "$controller" $length --seed "$seed" --bws "$bws" \
    --notes "$test, $label, trial $seed" --by reproduce_tests.sh --json)
  local id outcome seconds
  id=$(grep -o '"session_id":[0-9]*' <<<"$json" | cut -d: -f2)
  outcome=$(grep -o '"outcome":"[a-z_]*"' <<<"$json" | cut -d'"' -f4)
  seconds=$(grep -o '"seconds":[0-9.e+-]*' <<<"$json" | cut -d: -f2)
  printf '  %-6s %-6s %-11s seed %s: session %s, %s after %.2f s\n' "$test" "$label" \
    "$controller" "$seed" "$id" "$outcome" "$seconds" >&2
  echo "$id"
}

declare -A IDS
for condition in "0 bws0" "0.3 bws30"; do
  read -r bws label <<<"$condition"
  for test in test1 test2; do
    if [[ $test == test1 ]]; then
      protocol="Test 1"; length="--seconds 4"
    else
      protocol="Test 2"; length="--cycles 10"
    fi
    ids=()
    for controller in "${CONTROLLERS[@]}"; do
      for seed in 1 2 3; do
        ids+=("$(run "$test" "$protocol" "$length" "$bws" "$label" "$controller" "$seed")")
      done
    done
    IDS[$test-$label]=$(IFS=,; echo "${ids[*]}")
  done
done

# --- reports ---
for key in test1-bws0 test2-bws0 test1-bws30 test2-bws30; do
  test=${key%-*}; label=${key#*-}
  title="Paper $([[ $test == test1 ]] && echo 'Test 1' || echo 'Test 2') in simulation, $([[ $label == bws0 ]] && echo 'no body-weight support' || echo '30 % body-weight support')"
  echo "== $title (sessions ${IDS[$key]})"
  "$CLI" report --db "$DB" --sessions "${IDS[$key]}" --span 0.6:3.5 --title "$title" \
    --pdf "$OUT/$key.pdf" --csv "$OUT/$key.csv"
done
echo "reports in $OUT: $(cd "$OUT" && ls test*-bws*.pdf test*-bws*.csv | tr '\n' ' ')"
