#!/usr/bin/env bash
# Runs the libFuzzer harnesses of a DOME_FUZZ build (tests/fuzz, docs/FUZZING.md).
#   cmake/fuzz.sh <build-dir> <seconds-per-harness> [harness...]
# Each harness runs for the given time on a writable corpus,
# <build-dir>/fuzz-corpus/<name>, seeded from the build's seeds and kept
# between runs (delete it to start afresh). Crash, leak, timeout and
# out-of-memory inputs go to <build-dir>/fuzz-findings/<name>/, libFuzzer's
# output to <build-dir>/fuzz-logs/<name>.log (a report raised while an image
# codec runs is not in it: read_image captures the codec's stderr; the exit
# code and the artefact still count). Prints one line per harness
# and writes the same figures to <build-dir>/fuzz-summary.md. Exits 1 if any
# harness found something, 2 on bad usage.
# FUZZ_PARALLEL=<n> runs n harnesses at a time (default 1: the figures of
# one harness are not then shared with another's).
set -uo pipefail

if [ $# -lt 2 ] || ! [[ "$2" =~ ^[0-9]+$ ]] || [ "$2" -lt 1 ]; then
  echo "usage: fuzz.sh <build-dir> <seconds-per-harness> [harness...]" >&2
  exit 2
fi
build=$(cd "$1" && pwd) || exit 2
seconds=$2
shift 2
parallel=${FUZZ_PARALLEL:-1}
list="$build/tests/fuzz/fuzz-harnesses.txt"
if [ ! -f "$list" ]; then
  echo "fuzz: $list missing: configure $build with -DDOME_FUZZ=ON and build target dome_fuzzers" >&2
  exit 2
fi
if [ $# -gt 0 ]; then harnesses=("$@"); else mapfile -t harnesses < <(grep -v '^$' "$list"); fi

seeds="$build/tests/fuzz/seeds"
corpus_root="$build/fuzz-corpus"
findings_root="$build/fuzz-findings"
logs="$build/fuzz-logs"
mkdir -p "$corpus_root" "$findings_root" "$logs"

dict_of() {  # the dictionary fuzz-dicts.txt names for a harness, if any
  awk -v n="$1" '$1 == n { print $2 }' "$build/tests/fuzz/fuzz-dicts.txt"
}

run_one() {
  local name=$1 bin="$build/bin/fuzz_$1"
  local corpus="$corpus_root/$name" findings="$findings_root/$name"
  if [ ! -x "$bin" ]; then
    echo "fuzz: $bin missing (build target dome_fuzzers)" >"$logs/$name.log"
    return
  fi
  mkdir -p "$corpus" "$findings"
  # Seeds join what earlier runs found; -n keeps a corpus file of the same name.
  [ -d "$seeds/$name" ] && cp -n "$seeds/$name"/* "$corpus"/ 2>/dev/null
  local dict args=()
  dict=$(dict_of "$name")
  [ -n "$dict" ] && args+=("-dict=$dict")
  echo "fuzz: $name: ${seconds} s on $(ls "$corpus" | wc -l) inputs" >&2
  touch "$logs/$name.start"  # artefacts of earlier runs are not this run's findings
  # -timeout: one input may take 10 s; -rss_limit_mb also caps any one
  # allocation (malloc_limit_mb defaults to it): both are findings.
  "$bin" -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=2048 -timeout=10 \
    -artifact_prefix="$findings/" "${args[@]}" "$corpus" >"$logs/$name.log" 2>&1
  echo $? >"$logs/$name.rc"
}

running=0
for name in "${harnesses[@]}"; do
  run_one "$name" &
  running=$((running + 1))
  if [ "$running" -ge "$parallel" ]; then
    wait -n
    running=$((running - 1))
  fi
done
wait

# Figures from libFuzzer's log: the last status line (cov: edges, ft:
# features, corp: inputs/bytes) and the final stats.
stat() { sed -n "s/^stat::$2: *//p" "$logs/$1.log" | tail -1; }
status_field() { grep -E '^#[0-9]+' "$logs/$1.log" | tail -1 | sed -n "s/.* $2: \([^ ]*\).*/\1/p"; }

summary="$build/fuzz-summary.md"
{
  echo "| harness | runs | execs/s | cov | ft | corpus (files) | corpus (bytes) | findings |"
  echo "|---|---:|---:|---:|---:|---:|---:|---|"
} >"$summary"
found=0
for name in "${harnesses[@]}"; do
  rc=$(cat "$logs/$name.rc" 2>/dev/null || echo 2)
  runs=$(stat "$name" number_of_executed_units)
  speed=$(stat "$name" average_exec_per_sec)
  cov=$(status_field "$name" cov)
  ft=$(status_field "$name" ft)
  files=$(ls "$corpus_root/$name" 2>/dev/null | wc -l)
  bytes=$(du -sb "$corpus_root/$name" 2>/dev/null | cut -f1)
  artefacts=$(find "$findings_root/$name" -type f -newer "$logs/$name.start" 2>/dev/null | wc -l)
  result="none"
  if [ "$rc" != 0 ] || [ "$artefacts" -gt 0 ]; then
    found=1
    what=$(grep -m1 -oE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer): [a-z-]+|runtime error:.*|terminate called.*|deadly signal|out-of-memory|timeout' "$logs/$name.log")
    result="exit $rc, $artefacts artefact(s): ${what:-see $logs/$name.log}"
  fi
  printf '%-16s runs %10s  execs/s %6s  cov %5s  ft %6s  corpus %5s files  findings: %s\n' \
    "$name" "${runs:-?}" "${speed:-?}" "${cov:-?}" "${ft:-?}" "$files" "$result"
  echo "| $name | ${runs:-?} | ${speed:-?} | ${cov:-?} | ${ft:-?} | $files | ${bytes:-0} | $result |" >>"$summary"
done
echo "fuzz: ${seconds} s per harness; table in $summary" >&2
exit $found
