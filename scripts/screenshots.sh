#!/usr/bin/env bash
# Screenshots of each main screen of the real window, under Xvfb: the application visits the
# screens itself (--screenshot-dir), runs a short demo session for the live and review screens
# and grabs the window (QWidget::grab). Writes docs/screenshots/*.png on a fresh database.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
app="$BUILD_DIR/bin/exobalance"
if [ ! -x "$app" ]; then
  echo "screenshots: $app is missing; build it first (cmake --build $BUILD_DIR --target exobalance)" >&2
  exit 1
fi
out=${1:-docs/screenshots}
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# a fresh database (demo patient + the paper's protocols) and settings, so the pictures do not
# depend on this machine's data
LP_NUM_THREADS=${LP_NUM_THREADS:-1} xvfb-run -a -s "-screen 0 1400x900x24" \
  "$app" --db "$work/exobalance.db" --settings "$work/settings.ini" --screenshot-dir "$out"
ls -l "$out"/*.png
