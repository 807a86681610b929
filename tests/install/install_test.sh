#!/bin/sh
# install_test.sh <build dir> <scratch dir>: installs the build into a staging prefix, moves the
# installation elsewhere (so no path baked in at build time can serve), and runs a session from
# the installed files: the programs find resources/ and models/ next to themselves
# (<prefix>/share/exobalance, core/install/data_dirs.h). Then it takes the installed MJCF away
# and checks that the session fails naming the installed path: the installed files are the ones
# read, not the source tree's.
set -eu
build=$1
scratch=$2
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
rm -rf "$scratch"
mkdir -p "$scratch"
cmake --install "$build" --prefix "$scratch/staged/usr" >"$scratch/install.log" ||
  fail "cmake --install (see $scratch/install.log)"
mv "$scratch/staged" "$scratch/moved"
prefix=$scratch/moved/usr
share=$prefix/share/exobalance
unset EXO_RESOURCE_DIR EXO_MODELS_DIR || true

for program in exobalance exobalance-cli exobalance-drive-sim; do
  [ -x "$prefix/bin/$program" ] || fail "$program is not installed in $prefix/bin"
  if ldd "$prefix/bin/$program" | grep -q -e "$build" -e "not found"; then
    fail "$program links a library from the build tree or a missing one: $(ldd "$prefix/bin/$program")"
  fi
done
for file in resources/model/exo_human.xml resources/gait/humanoid3d_walk.txt \
  resources/hw/exo_drives.json models/bdmg/bdmg.policy models/bdmg/MODEL_CARD.md; do
  [ -f "$share/$file" ] || fail "$share/$file is not installed"
done
if [ -e "$share/models/bdmg/training" ]; then
  fail "the training checkpoints and logs are installed"
fi

cli=$prefix/bin/exobalance-cli
db=$scratch/clinic.db
"$cli" patient add --db "$db" --code P-INST --name "Install Test" --birth-year 1970 --sex female \
  --height-m 1.70 --weight-kg 68 >/dev/null || fail "patient add"
for controller in position bdmg; do
  out=$("$cli" session run --db "$db" --patient P-INST --controller "$controller" --seconds 1 \
    --json 2>"$scratch/err.txt") || fail "session run --controller $controller: $(cat "$scratch/err.txt")"
  echo "$out" | tail -n 1 | grep -q '"status": *"completed"' ||
    fail "session run --controller $controller: $out"
done
echo "sessions from the installed files: ok"

mv "$share/resources/model/exo_human.xml" "$scratch/exo_human.xml"
if "$cli" session run --db "$db" --patient P-INST --controller position --seconds 1 \
  >"$scratch/out.txt" 2>"$scratch/err.txt"; then
  fail "a session ran without the installed MJCF (read from elsewhere)"
fi
grep -q "$share/resources/model/exo_human.xml" "$scratch/err.txt" ||
  fail "the error does not name the installed MJCF: $(cat "$scratch/err.txt")"
echo "without the installed MJCF the session fails naming it: ok"
rm -rf "$scratch"
