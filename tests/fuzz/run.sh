#!/usr/bin/env bash
# Fuzzes each harness of tests/fuzz for a fixed time under ASan + UBSan (the `fuzz` preset's build)
# and fails on any crash, leak, timeout or out-of-memory (libFuzzer exits non-zero and leaves the
# input in the artifact folder printed below). New inputs go to a scratch folder; the kept,
# minimised corpus in tests/fuzz/corpus/ is only read.
#
#   tests/fuzz/run.sh [SECONDS_PER_HARNESS]          # what .ci/run does (default 30 s each)
#   tests/fuzz/run.sh --minimise HARNESS DIR...       # merge DIRs into tests/fuzz/corpus/HARNESS
#
# A crash becomes a regression: copy the artifact into tests/fuzz/regressions/HARNESS/ (named
# after what it found); corpus_replay_test.cpp replays those folders on every ctest.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${SOFTIK_FUZZ_BUILD:-build/fuzz}
harnesses=(scene waypoints expression png image_diff)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}

# Per harness: the largest input worth trying (scenes are small; PNGs need room for chunks).
max_len() {
  case $1 in
    scene) echo 16384 ;;
    waypoints) echo 4096 ;;
    expression) echo 512 ;;
    png) echo 65536 ;;
    image_diff) echo 20000 ;;
  esac
}
dict_args() { [ "$1" = scene ] && echo "-dict=tests/fuzz/scene.dict" || true; }

if [ "${1:-}" = --minimise ]; then
  h=$2; shift 2
  mkdir -p "tests/fuzz/corpus/$h"
  tmp=$(mktemp -d)
  "$build/tests/fuzz/${h}_fuzzer" -merge=1 -max_len="$(max_len "$h")" $(dict_args "$h") "$tmp" "tests/fuzz/corpus/$h" "$@"
  rm -rf "tests/fuzz/corpus/$h" && mv "$tmp" "tests/fuzz/corpus/$h"
  echo "fuzz: tests/fuzz/corpus/$h now holds $(ls "tests/fuzz/corpus/$h" | wc -l) inputs"
  exit 0
fi

seconds=${1:-30}
status=0
for h in "${harnesses[@]}"; do
  work=$(mktemp -d "${TMPDIR:-/tmp}/softik-fuzz-$h.XXXXXX")
  mkdir -p "$work/new"
  echo "fuzz: $h for $seconds s (artifacts in $work)"
  if ! "$build/tests/fuzz/${h}_fuzzer" $(dict_args "$h") -max_total_time="$seconds" -timeout=60 \
      -rss_limit_mb=3072 -max_len="$(max_len "$h")" -print_final_stats=1 -artifact_prefix="$work/" \
      "$work/new" "tests/fuzz/corpus/$h" > "$work/log" 2>&1; then
    echo "fuzz: $h FAILED; the end of its log ($work/log):"
    tail -n 60 "$work/log"
    ls -l "$work" | grep -E 'crash-|leak-|timeout-|oom-' || true
    status=1
  else
    grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb|cov: ' "$work/log" | tail -n 3 | sed "s/^/fuzz: $h: /"
    rm -rf "$work"
  fi
done
exit $status
