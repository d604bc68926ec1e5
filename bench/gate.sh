#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The timing-regression gate: each stage of bench/gate.cpp's fixed workload run under valgrind's
# callgrind on one thread, its instructions counted and compared with bench/gate_baseline.txt.
# Fails (exit 1) when a stage has grown by more than the tolerance; prints each stage's ratio.
# Also an advisory wall-clock check (never fails): each stage's time over a calibration loop's,
# against the baseline's ratio.
#
#   bench/gate.sh [--build DIR] [--update] [--stage NAME] [--extra-work NAME] [--tolerance F]
#
#   --update          write the counts as the new baseline (make bench-baseline; say why in the
#                     commit)
#   --stage NAME      only this stage (repeatable)
#   --extra-work NAME run NAME's work once more than counted on: a deliberately slowed stage,
#                     which the gate must catch
#   --tolerance F     the largest growth allowed, as a fraction (default 0.05)
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
build="$here/../build"
baseline="$here/gate_baseline.txt"
update=0
tolerance=0.05
extra=""
only=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --update) update=1; shift ;;
    --stage) only+=("$2"); shift 2 ;;
    --extra-work) extra="$2"; shift 2 ;;
    --tolerance) tolerance="$2"; shift 2 ;;
    *) echo "gate.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
gate="$build/plinth_gate"
if [ ! -x "$gate" ]; then
  echo "gate.sh: $gate is missing: build it first (cmake --build build --target plinth_gate)" >&2
  exit 2
fi
command -v valgrind >/dev/null || { echo "gate.sh: valgrind is missing (apt-get install valgrind)" >&2; exit 2; }

stages=("${only[@]}")
if [ ${#stages[@]} -eq 0 ]; then
  mapfile -t stages < <("$gate" --stages)
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# the instructions of one stage, counted by callgrind
count() {
  local stage="$1" flags=()
  [ "$stage" = "$extra" ] && flags=(--extra-work)
  valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$work/$stage.out" \
    "$gate" "$stage" "${flags[@]}" >"$work/$stage.log" 2>&1 || {
    echo "gate.sh: $stage failed under valgrind:" >&2
    tail -20 "$work/$stage.log" >&2
    exit 2
  }
  awk '/^totals:/ { print $2 }' "$work/$stage.out"
}

# the wall-clock ratios, measured natively in one run (advisory)
"$gate" --wall >"$work/wall.txt"

failed=0
printf '%-12s %16s %16s %8s   %s\n' stage instructions baseline ratio "wall/calibration (baseline)"
: >"$work/new.txt"
for stage in "${stages[@]}"; do
  n="$(count "$stage")"
  wall="$(awk -v s="$stage" '$1 == s { print $3 }' "$work/wall.txt")"
  echo "$stage $n $wall" >>"$work/new.txt"
  base="$( [ -f "$baseline" ] && awk -v s="$stage" '$1 == s { print $2 }' "$baseline" || true)"
  base_wall="$( [ -f "$baseline" ] && awk -v s="$stage" '$1 == s { print $3 }' "$baseline" || true)"
  if [ -z "$base" ]; then
    printf '%-12s %16s %16s %8s   %s\n' "$stage" "$n" "-" "-" "$wall"
    [ "$update" = 1 ] || { echo "gate.sh: no baseline for $stage (make bench-baseline)" >&2; failed=1; }
    continue
  fi
  ratio="$(awk -v a="$n" -v b="$base" 'BEGIN { printf "%.4f", a / b }')"
  verdict="$(awk -v r="$ratio" -v t="$tolerance" 'BEGIN { print (r > 1 + t) ? "SLOWER" : "" }')"
  printf '%-12s %16s %16s %8s   %s (%s) %s\n' "$stage" "$n" "$base" "$ratio" "$wall" "$base_wall" "$verdict"
  [ -n "$verdict" ] && failed=1
done

if [ "$update" = 1 ]; then
  {
    echo "# The regression gate's baseline (bench/gate.sh --update, make bench-baseline):"
    echo "# stage, callgrind instructions (one thread), wall time over the calibration loop's."
    cat "$work/new.txt"
  } >"$baseline"
  echo "gate.sh: wrote $baseline"
  exit 0
fi
if [ "$failed" = 1 ]; then
  echo "gate.sh: FAILED: a stage grew by more than $(awk -v t="$tolerance" 'BEGIN { print t * 100 }')% (or has no baseline)" >&2
  exit 1
fi
echo "gate.sh: passed (every stage within $(awk -v t="$tolerance" 'BEGIN { print t * 100 }')% of the baseline)"
