#!/usr/bin/env bash
# Writes the help text of exobalance-cli and exobalance-lab into README.md's "Command line"
# section: the fenced block after each "<!-- usage: PROGRAM -->" line. The text comes from the
# command table (app/cli/command_table.cpp); tests/app/command_table_test.cpp fails until the
# README holds it. Usage: scripts/readme_usage.sh [BUILD_DIR]   (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
python3 - "$build" <<'PY'
import subprocess, sys
build = sys.argv[1]
lines = open("README.md").read().split("\n")
out, i = [], 0
while i < len(lines):
    out.append(lines[i])
    if lines[i].startswith("<!-- usage: ") and lines[i].endswith(" -->"):
        program = lines[i][len("<!-- usage: "):-len(" -->")]
        usage = subprocess.run([f"{build}/bin/{program}", "help"], check=True,
                               capture_output=True, text=True).stdout
        j = i + 1
        if j >= len(lines) or lines[j] != "```":
            sys.exit(f"README.md: no code block after {lines[i]}")
        k = lines.index("```", j + 1)
        out += ["```"] + usage.rstrip("\n").split("\n") + ["```"]
        i = k
    i += 1
open("README.md", "w").write("\n".join(out))
PY
