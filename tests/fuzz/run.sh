#!/usr/bin/env bash
# Fuzzes each harness of tests/fuzz under ASan + UBSan (the `fuzz` preset's build) and fails on any
# crash, leak, timeout or out-of-memory (libFuzzer exits non-zero and leaves the input in the
# artifact folder printed below). Each harness first replays the kept corpus and the regression
# inputs, then mutates them.
#
# Reproducible, so CI cannot flake: the random seed is fixed (SOFTIK_FUZZ_SEED, default 1) and each
# harness stops after a fixed number of executions (SOFTIK_FUZZ_RUNS, default: per harness below,
# 20-40 s each on a loaded 2-core machine). The same commit therefore runs the same inputs on every
# machine; a failure is found again by rerunning. SECONDS_PER_HARNESS only caps a slow machine
# (libFuzzer then stops early, with exit 0). To explore, pick a new seed: SOFTIK_FUZZ_SEED=0 is
# random, and SOFTIK_FUZZ_RUNS=-1 with a long SECONDS_PER_HARNESS runs until the time is up.
# New inputs go to a scratch folder; the kept, minimised corpus in tests/fuzz/corpus/ is only read.
#
#   tests/fuzz/run.sh [SECONDS_PER_HARNESS]          # what .ci/run does (default 60 s cap each)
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
# Per harness: executions in a CI run (measured rates under ASan + UBSan: see docs/fuzzing.md).
runs() {
  case $1 in
    scene) echo 40000 ;;
    waypoints) echo 5000 ;;
    expression) echo 12000 ;;
    png) echo 3000 ;;
    image_diff) echo 100000 ;;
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

seconds=${1:-60}
seed=${SOFTIK_FUZZ_SEED:-1}
status=0
for h in "${harnesses[@]}"; do
  work=$(mktemp -d "${TMPDIR:-/tmp}/softik-fuzz-$h.XXXXXX")
  mkdir -p "$work/new"
  n=${SOFTIK_FUZZ_RUNS:-$(runs "$h")}
  echo "fuzz: $h, $n runs from seed $seed, at most $seconds s (artifacts in $work)"
  t0=$(date +%s)
  inputs=("tests/fuzz/corpus/$h")
  [ -d "tests/fuzz/regressions/$h" ] && inputs+=("tests/fuzz/regressions/$h")
  if ! "$build/tests/fuzz/${h}_fuzzer" $(dict_args "$h") -seed="$seed" -runs="$n" -max_total_time="$seconds" \
      -timeout=60 -rss_limit_mb=3072 -max_len="$(max_len "$h")" -print_final_stats=1 -artifact_prefix="$work/" \
      "$work/new" "${inputs[@]}" > "$work/log" 2>&1; then
    echo "fuzz: $h FAILED; the end of its log ($work/log):"
    tail -n 60 "$work/log"
    ls -l "$work" | grep -E 'crash-|leak-|timeout-|oom-' || true
    status=1
  else
    grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb|cov: ' "$work/log" | tail -n 3 | sed "s/^/fuzz: $h: /"
    echo "fuzz: $h: $(( $(date +%s) - t0 )) s"
    rm -rf "$work"
  fi
done
exit $status
