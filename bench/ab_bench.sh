#!/usr/bin/env bash
# Paired A/B rounds of two cluster_bench builds (the issue's own benchmark; a variant built by
# bench/variant.sh --target cluster_bench): A then B, ROUNDS times, each a fresh process of
#   cluster_bench --benchmark_filter='PlanarClusters/(MODELS)' --benchmark_repetitions=3
#                 --benchmark_report_aggregates_only=true
# and the machine's state after each pair (what a line CPU 0 wrote costs CPU 1, by
# core_latency: over 50 ns, the vCPUs share no cache, "dear"; else "cheap"). Then, for each
# state, benchmark and build: the median of the rounds' medians, their range, the median of
# B / A over the pairs and in how many B was faster; and the kitchen's 2 threads over 1.
#
#   bench/ab_bench.sh ROUNDS A B [--models 'ycb_mug|tum_kitchen'] [--build DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="$here/build"
models="ycb_mug|tum_kitchen"
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --models) models="$2"; shift 2 ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) args+=("$1"); shift ;;
  esac
done
if [ ${#args[@]} -ne 3 ]; then
  echo "usage: bench/ab_bench.sh ROUNDS A B [--models 'ycb_mug|tum_kitchen'] [--build DIR]" >&2
  exit 2
fi
rounds="${args[0]}" a="${args[1]}" b="${args[2]}"
for bin in "$a" "$b" "$build/core_latency"; do
  if [ ! -x "$bin" ]; then
    echo "ab_bench.sh: $bin: not an executable" >&2
    exit 1
  fi
done
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# one run's medians: ROUND BUILD MODEL THREADS MS, a line each
medians() {
  "$2" --benchmark_filter="PlanarClusters/($models)/" --benchmark_repetitions=3 \
       --benchmark_report_aggregates_only=true 2>/dev/null |
    awk -v i="$1" -v x="$3" '/_median/ {
      split($1, p, "/"); t = p[3]; sub("threads:", "", t)
      ms = $2; if ($3 == "us") ms /= 1000; if ($3 == "s") ms *= 1000
      print i, x, p[2], t, ms }'
}
for i in $(seq "$rounds"); do
  medians "$i" "$a" A | tee -a "$log"
  medians "$i" "$b" B | tee -a "$log"
  state=$("$build/core_latency" 4096 | sed -n 's/.*on CPU 1 \([0-9.]*\) ns.*/\1/p')
  echo "$i state $state" | tee -a "$log"
done
python3 - "$log" <<'EOF'
import collections, statistics as s, sys
state, rows = {}, []
for line in open(sys.argv[1]):
    w = line.split()
    if len(w) == 3 and w[1] == "state":
        state[int(w[0])] = float(w[2])
    elif len(w) == 5:
        rows.append((int(w[0]), w[1], w[2], w[3], float(w[4])))
for name, keep in (("dear", lambda ns: ns > 50), ("cheap", lambda ns: ns <= 50)):
    runs = collections.defaultdict(dict)
    for i, x, model, threads, ms in rows:
        if i in state and keep(state[i]):
            runs[(model, threads)].setdefault(x, {})[i] = ms
    if not runs:
        continue
    print(f"{name} state:")
    for (model, threads), by in sorted(runs.items()):
        A, B = by.get("A", {}), by.get("B", {})
        pairs = sorted(set(A) & set(B))
        if not pairs:
            continue
        r = [B[i] / A[i] for i in pairs]
        print(f"  {model}, {threads} thread(s): A {s.median(A.values()):.3f} ms "
              f"({min(A.values()):.2f}-{max(A.values()):.2f}), B {s.median(B.values()):.3f} ms "
              f"({min(B.values()):.2f}-{max(B.values()):.2f}); B / A median {s.median(r):.3f}, "
              f"B faster in {sum(x < 1 for x in r)} of {len(r)}")
    for x in "AB":
        one = runs.get(("tum_kitchen", "1"), {}).get(x, {})
        two = runs.get(("tum_kitchen", "2"), {}).get(x, {})
        q = [one[i] / two[i] for i in sorted(set(one) & set(two))]
        if q:
            print(f"  kitchen 2 threads over 1, {x}: median {s.median(q):.2f}x "
                  f"({min(q):.2f}-{max(q):.2f}), {sum(v < 1.7 for v in q)} of {len(q)} under 1.70x")
EOF
