#!/usr/bin/env bash
# Speed figures for docs/PERFORMANCE.md. Usage: bench.sh BUILD_DIR
set -euo pipefail
BUILD=$(realpath "$1")
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

echo "== projection (Google Benchmark)"
"$BUILD/bin/bench_sweet_spot" --benchmark_min_time=0.5

echo "== project: dome project on 1 000 000 points"
/usr/bin/python3 - "$TMP/million.csv" <<'PY'
import random, sys
random.seed(1)
with open(sys.argv[1], "w") as f:
    f.write("x_px,y_px\n")
    for _ in range(1000000):
        f.write("%.4f,%.4f\n" % (random.uniform(0, 1024), random.uniform(0, 768)))
PY
TIMEFORMAT="dome project, 1e6 points: %R s wall"
time "$BUILD/bin/dome" project --settings=0.43,-0.28,0,-0.6 --in "$TMP/million.csv" --out "$TMP/out.csv" > /dev/null
