#!/usr/bin/env bash
# Paired A/B rounds of two cluster_calls builds (bench/variant.sh): A then B, ROUNDS times, each
# a fresh process of CALLS calls; the machine's state after each pair (what a line CPU 0 wrote
# costs CPU 1, by core_latency). On the shared VMs here the times move by 20-50% within minutes,
# so only the rounds' paired figures mean anything: the median of B - A, the median of B / A,
# and in how many rounds B was faster.
#
#   bench/ab.sh ROUNDS MODEL THREADS CALLS A B [--build DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="$here/build"
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) args+=("$1"); shift ;;
  esac
done
if [ ${#args[@]} -ne 6 ]; then
  echo "usage: bench/ab.sh ROUNDS MODEL THREADS CALLS A B [--build DIR]" >&2
  exit 2
fi
rounds="${args[0]}" model="${args[1]}" threads="${args[2]}" calls="${args[3]}"
a="${args[4]}" b="${args[5]}"
for bin in "$a" "$b" "$build/core_latency"; do
  if [ ! -x "$bin" ]; then
    echo "ab.sh: $bin: not an executable" >&2
    exit 1
  fi
done
# the median call of one run
median() { "$1" "$model" "$threads" "$calls" | sed -n 's/.*median \([0-9.]*\) ms.*/\1/p'; }
log=$(mktemp)
trap 'rm -f "$log"' EXIT
echo "round  A ms  B ms  cross-core ns"
for i in $(seq "$rounds"); do
  ta=$(median "$a")
  tb=$(median "$b")
  state=$("$build/core_latency" 4096 | sed -n 's/.*on CPU 1 \([0-9.]*\) ns.*/\1/p')
  echo "$i $ta $tb $state" | tee -a "$log"
done
python3 - "$log" <<'EOF'
import statistics as s, sys
rows = [tuple(map(float, l.split()[1:3])) for l in open(sys.argv[1])]
d = [b - a for a, b in rows]
print(f"A median {s.median(a for a, _ in rows):.3f} ms, B median {s.median(b for _, b in rows):.3f} ms; "
      f"B - A median {s.median(d):+.3f} ms, B / A median {s.median(b / a for a, b in rows):.4f}; "
      f"B faster in {sum(x < 0 for x in d)} of {len(rows)} rounds")
EOF
