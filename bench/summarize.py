#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""A short Markdown table of Google Benchmark JSON results (make bench writes it beside them).

    bench/summarize.py RESULTS_DIR > RESULTS_DIR/summary.md

One row per benchmark (the median of repeated runs where there are aggregates): its suite, name,
real time and every rate counter (items/s and the suites' own, such as rays_per_s).
"""
import json
import pathlib
import sys


def rate(x):
    """A rate with a unit prefix."""
    for scale, prefix in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if abs(x) >= scale:
            return f"{x / scale:.3g} {prefix}/s"
    return f"{x:.3g} /s"


def rows(path):
    data = json.loads(path.read_text())
    runs = data.get("benchmarks", [])
    # the medians where the runs were repeated, else the runs themselves
    medians = [b for b in runs if b.get("aggregate_name") == "median"]
    for b in medians or [b for b in runs if b.get("run_type", "iteration") == "iteration"]:
        if b.get("error_occurred"):
            yield path.stem, b.get("run_name", b["name"]), "skipped: " + b.get("error_message", ""), ""
            continue
        counters = [f"{k} {rate(v)}" for k, v in sorted(b.items())
                    if k.endswith("_per_second") or k.endswith("_per_s")]
        yield (path.stem, b.get("run_name", b["name"]),
               f"{b['real_time']:.4g} {b.get('time_unit', 'ns')}", ", ".join(counters))


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    folder = pathlib.Path(sys.argv[1])
    files = sorted(folder.glob("*_bench.json"))
    if not files:
        print(f"summarize.py: no *_bench.json in {folder}", file=sys.stderr)
        return 2
    print("| suite | benchmark | time | rates |")
    print("|---|---|---:|---|")
    for f in files:
        for suite, name, time, counters in rows(f):
            print(f"| {suite} | {name} | {time} | {counters} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
