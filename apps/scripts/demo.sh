#!/usr/bin/env bash
# The main job on the bundled data (README quick start, `make demo`).
# Writes REPORT/README.md with the figures and tables of each step.
# Usage: demo.sh path/to/dome REPORT_DIR
set -euo pipefail
DOME=$(realpath "$1")
REPORT=$2
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
PY=/usr/bin/python3   # Debian's, which has python3-matplotlib
mkdir -p "$REPORT"
REPORT=$(realpath "$REPORT")
WORK="$REPORT/work"
mkdir -p "$WORK"
step() { echo "demo: $*" >&2; }

{
  echo "# Dome toolkit report"
  echo
  echo "Made by \`make demo\` on $(date -u '+%Y-%m-%d %H:%M UTC') from the bundled data in \`testdata/\`."
  echo
} > "$REPORT/README.md.tmp"

# --- 1. The sweet-spot model: how the stitcher moves the picture ------------
step "sweet-spot displacement field"
SETTINGS="0.43,-0.28,0,-0.6"   # the settings that looked right in the thesis (section 4.2)
"$PY" "$HERE/make_grid.py" --step 16 > "$WORK/grid.csv"
"$DOME" project --settings="$SETTINGS" --in "$WORK/grid.csv" --out "$WORK/grid_mapped.csv" --json > "$WORK/project.json"
"$PY" "$HERE/plot_displacement.py" "$WORK/grid.csv" "$WORK/grid_mapped.csv" "$SETTINGS" "$REPORT/displacement.png"
{
  echo "## 1. Sweet-spot model"
  echo
  echo "Where the stitcher draws each point of the reference frame (all settings zero) when the eye and"
  echo "lens settings are EY, EZ, LY, LZ = $SETTINGS (SPEC §3, thesis eqs. 4.6–4.8)."
  echo
  echo '```'
  cat "$WORK/project.json"
  echo '```'
  echo
  echo "![displacement field](displacement.png)"
  echo
} >> "$REPORT/README.md.tmp"

mv "$REPORT/README.md.tmp" "$REPORT/README.md"
step "report written to $REPORT/README.md"
