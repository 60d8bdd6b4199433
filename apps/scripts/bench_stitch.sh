#!/usr/bin/env bash
# The stitcher beside ffmpeg's v360 filter and a bare cv::remap, in one run
# (issue 3; docs/PERFORMANCE.md "Cube-face stitcher").
#
# Same work for all three: six 512 x 512 faces (a c6x1 strip for ffmpeg),
# bilinear, to a 180-degree fisheye frame of 1024 x 768 and of 4096 x 3072,
# on 1 and on 2 threads.
#   ours:   dome bench stitch --compare (ring refresh + our remap kernel,
#           projection/remap_kernel.h, AVX2 where the CPU has it; median ms
#           per frame; the bare cv::remap through the same maps is timed
#           interleaved with it: the floor)
#   ffmpeg: v360=input=c6x1:output=fisheye:interp=linear, raw RGB frames in,
#           null muxer out; ms per frame = (wall time of N+K frames - wall
#           time of K frames) / N, which removes start-up and v360's own
#           table build, minus the same pipeline with the null filter (the
#           cost of reading raw frames), so ffmpeg is charged for v360 only.
# Wall and CPU (all threads) milliseconds are both reported: on a shared
# machine wall time also counts waiting for a core.
#
# Usage: bench_stitch.sh BUILD_DIR [OUT_DIR]   (writes OUT_DIR/bench_stitch.json
# and OUT_DIR/bench_stitch.md; OUT_DIR defaults to a temporary folder)
set -euo pipefail
BUILD=$(realpath "$1")
DOME="$BUILD/bin/dome"
OUT=${2:-}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
FACE=512
FRAMES_SMALL=${FRAMES_SMALL:-200}   # frames per measurement at 1024 x 768
FRAMES_LARGE=${FRAMES_LARGE:-20}    # at 4096 x 3072

"$DOME" faces --kind smooth --face-px $FACE --out "$TMP/faces" > /dev/null
# c6x1 in ffmpeg's default face order (in_forder=rludfb): right left up down front back.
ffmpeg -hide_banner -loglevel error -nostdin \
  -i "$TMP/faces/right.png" -i "$TMP/faces/left.png" -i "$TMP/faces/top.png" \
  -i "$TMP/faces/bottom.png" -i "$TMP/faces/front.png" -i "$TMP/faces/back.png" \
  -filter_complex hstack=inputs=6 -pix_fmt rgb24 -f rawvideo "$TMP/strip.rgb"

# "wall cpu" seconds of ffmpeg on LOOPS+1 frames through FILTER (cpu = user
# + system): the least of three runs each (the machine is shared; the least
# is the least disturbed).
ff_seconds() {  # threads loops filter
  for _ in 1 2 3; do
    ffmpeg -hide_banner -nostdin -benchmark -threads "$1" -filter_threads "$1" \
      -f rawvideo -pix_fmt rgb24 -s $((6 * FACE))x$FACE -stream_loop "$2" -i "$TMP/strip.rgb" \
      -vf "$3" -f null - 2>&1 | sed -n 's/.*utime=\([0-9.]*\)s stime=\([0-9.]*\)s rtime=\([0-9.]*\)s.*/\3 \1 \2/p'
  done | /usr/bin/python3 -c "
import sys
rows = [list(map(float, l.split())) for l in sys.stdin if l.strip()]
print(min(r[0] for r in rows), min(r[1] + r[2] for r in rows))"
}
# "wall_ms cpu_ms" per frame of FILTER over N frames, start-up removed.
ff_ms() {  # threads n filter
  local short long
  short=$(ff_seconds "$1" 4 "$3")
  long=$(ff_seconds "$1" $(( $2 + 4 )) "$3")
  /usr/bin/python3 -c "
s = list(map(float, '$short'.split())); l = list(map(float, '$long'.split()))
print(max(0.0, (l[0] - s[0]) * 1000.0 / $2), max(0.0, (l[1] - s[1]) * 1000.0 / $2))"
}

echo "[" > "$TMP/rows.json"
first=1
for size in 1024x768 4096x3072; do
  W=${size%x*}
  H=${size#*x}
  N=$FRAMES_SMALL
  [ "$W" -gt 2000 ] && N=$FRAMES_LARGE
  VFOV=$(/usr/bin/python3 -c "print(180.0 * $H / $W)")
  for T in 1 2; do
    ours=$("$DOME" bench stitch --face-px $FACE --width "$W" --height "$H" --threads "$T" --frames "$N" --compare --json)
    v360=$(ff_ms "$T" "$N" "v360=input=c6x1:output=fisheye:interp=linear:w=$W:h=$H:h_fov=180:v_fov=$VFOV")
    pass=$(ff_ms "$T" "$N" "null")
    [ $first -eq 1 ] || echo "," >> "$TMP/rows.json"
    first=0
    /usr/bin/python3 - "$ours" "$v360" "$pass" "$T" "$W" "$H" >> "$TMP/rows.json" <<'PY'
import json, sys
ours = json.loads(sys.argv[1])
v360, passthrough = list(map(float, sys.argv[2].split())), list(map(float, sys.argv[3].split()))
ffmpeg = max(v360[0] - passthrough[0], 1e-9)
ffmpeg_cpu = max(v360[1] - passthrough[1], 1e-9)
row = {"width": int(sys.argv[5]), "height": int(sys.argv[6]), "threads": int(sys.argv[4]),
       "ours_ms": ours["ms_per_frame"], "remap_ms": ours["remap_ms_per_frame"],
       "ratio_to_remap": ours["ratio_to_remap"], "table_ms": ours["table_ms"], "kernel": ours["kernel"],
       "ours_cpu_ms": ours["cpu_ms_per_frame"], "remap_cpu_ms": ours["remap_cpu_ms_per_frame"],
       "cpu_ratio_to_remap": ours["cpu_ratio_to_remap"], "table_cpu_ms": ours["table_cpu_ms"],
       "ffmpeg_v360_ms": ffmpeg, "ffmpeg_v360_cpu_ms": ffmpeg_cpu,
       "ffmpeg_raw_ms": v360[0], "ffmpeg_passthrough_ms": passthrough[0],
       "speedup_vs_ffmpeg": ffmpeg / ours["ms_per_frame"],
       "cpu_speedup_vs_ffmpeg": ffmpeg_cpu / ours["cpu_ms_per_frame"]}
print(json.dumps(row), end="")
PY
  done
done
echo "]" >> "$TMP/rows.json"

/usr/bin/python3 - "$TMP/rows.json" "$TMP/table.md" <<'PY'
import json, sys
rows = json.load(open(sys.argv[1]))
lines = ["| output | threads | ours ms (cpu) | bare cv::remap ms (cpu) | ours / remap (cpu) | ffmpeg v360 ms (cpu) | ffmpeg / ours (cpu) | table build ms (cpu) |",
         "|---|---|---|---|---|---|---|---|"]
for r in rows:
    lines.append("| %d x %d | %d | %.2f (%.2f) | %.2f (%.2f) | %.3f (%.3f) | %.1f (%.1f) | %.1f (%.1f) | %.1f (%.1f) |" % (
        r["width"], r["height"], r["threads"], r["ours_ms"], r["ours_cpu_ms"], r["remap_ms"], r["remap_cpu_ms"],
        r["ratio_to_remap"], r["cpu_ratio_to_remap"], r["ffmpeg_v360_ms"], r["ffmpeg_v360_cpu_ms"],
        r["speedup_vs_ffmpeg"], r["cpu_speedup_vs_ffmpeg"], r["table_ms"], r["table_cpu_ms"]))
open(sys.argv[2], "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
if [ -n "$OUT" ]; then
  mkdir -p "$OUT"
  cp "$TMP/rows.json" "$OUT/bench_stitch.json.tmp" && mv "$OUT/bench_stitch.json.tmp" "$OUT/bench_stitch.json"
  cp "$TMP/table.md" "$OUT/bench_stitch.md.tmp" && mv "$OUT/bench_stitch.md.tmp" "$OUT/bench_stitch.md"
fi
