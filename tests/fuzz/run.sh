#!/usr/bin/env bash
# Run plinth's libFuzzer targets (built by `make fuzz` in a PLINTH_FUZZ build folder).
#
#   tests/fuzz/run.sh [--build DIR] [--seconds N] [--jobs N] [--replay] [TARGET...]
#
# Each target runs for --seconds (default 600) over its grown corpus (DIR/fuzz/corpus/TARGET,
# kept between runs), the seeds plinth_fuzz_seeds writes (DIR/fuzz/seeds/TARGET) and the
# regression inputs (tests/fuzz/regressions/TARGET); --jobs targets at a time (default: cores).
# A finding (crash, leak, timeout, out-of-memory or a broken rule) is written to
# DIR/fuzz/findings/TARGET/; the script then exits 1. --replay runs every seed and regression
# input once instead (what CI does). Default targets: all four.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build=build-fuzz
seconds=600
jobs=$(nproc)
replay=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --replay) replay=1; shift ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "run.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(load_model read_pcd sweep_spec cache_entry)
if ! [[ "$seconds" =~ ^[0-9]+$ && "$jobs" =~ ^[1-9][0-9]*$ ]]; then
  echo "run.sh: --seconds and --jobs take whole numbers" >&2
  exit 2
fi
for t in "${targets[@]}"; do
  if [ ! -x "$build/fuzz_$t" ]; then
    echo "run.sh: no fuzzer $build/fuzz_$t (build it with make fuzz, or pass --build)" >&2
    exit 2
  fi
done

# the seeds, written afresh
root="$build/fuzz"
rm -rf "$root/seeds"
"$build/plinth_fuzz_seeds" "$root/seeds"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$here/../sanitizers/lsan.supp}"

# one target: replayed once, or fuzzed for the set time; its log in findings/TARGET.log
run_target() {
  local t="$1" findings="$root/findings/$1"
  rm -rf "$findings"
  mkdir -p "$root/corpus/$t" "$findings"
  local inputs=("$root/seeds/$t")
  [ -d "$here/regressions/$t" ] && inputs+=("$here/regressions/$t")
  if [ "$replay" -eq 1 ]; then
    "$build/fuzz_$t" -runs=0 -timeout=60 -rss_limit_mb=4096 -artifact_prefix="$findings/" \
      "${inputs[@]}" > "$root/findings/$t.log" 2>&1
  else
    "$build/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 -max_len=65536 \
      -print_final_stats=1 -artifact_prefix="$findings/" "$root/corpus/$t" "${inputs[@]}" \
      > "$root/findings/$t.log" 2>&1
  fi
}

status=0
pids=()
names=()
for t in "${targets[@]}"; do
  # at most --jobs at a time
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do
    sleep 1
  done
  run_target "$t" &
  pids+=($!)
  names+=("$t")
done
for k in "${!pids[@]}"; do
  t="${names[$k]}"
  rc=0
  wait "${pids[$k]}" || rc=$?
  found=$(find "$root/findings/$t" -type f | wc -l)
  runs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$root/findings/$t.log" | grep -Eo '[0-9]+$' || true)
  corpus=$(find "$root/corpus/$t" -type f | wc -l)
  if [ "$rc" -ne 0 ] || [ "$found" -ne 0 ]; then
    status=1
    echo "fuzz $t: FOUND a fault (exit $rc, $found inputs in $root/findings/$t/); log: $root/findings/$t.log"
    grep -E "ERROR:|plinth fuzz|SUMMARY" "$root/findings/$t.log" | head -5 || true
  elif [ "$replay" -eq 1 ]; then
    echo "fuzz $t: every seed and regression input replayed cleanly"
  else
    echo "fuzz $t: ${seconds} s, ${runs:-?} inputs run, corpus of $corpus, no finding"
  fi
done
exit "$status"
