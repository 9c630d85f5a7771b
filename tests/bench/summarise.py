#!/usr/bin/env python3
"""A markdown table of any Google Benchmark JSON output, for docs/benchmarks.md.

    build/bench/bench_pipeline --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
        --benchmark_out=pipeline.json --benchmark_out_format=json
    python3 tests/bench/summarise.py pipeline.json [--counters total_ms,classify_ms] [--filter REGEX]

One row per benchmark: mean CPU ms (± the standard deviation over the repetitions when there are several), mean wall
ms, and the chosen counters' means (all of them when --counters is not given). Every benchmark here is
single-threaded, so CPU time is the code's own cost and wall time also holds what other processes took.
bench_candidates has its own summariser with the PCL ratios (summarise_candidates.py).
"""

import argparse
import json
import re
import sys

SCALE_TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
NOT_COUNTERS = {
    "name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
    "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit", "aggregate_name",
    "aggregate_unit", "label", "error_occurred", "error_message",
}


def number(value):
    if value is None:
        return ""
    if abs(value) >= 100:
        return f"{value:.0f}"
    if abs(value) >= 10:
        return f"{value:.1f}"
    return f"{value:.2f}"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("json")
    parser.add_argument("--counters", default=None, help="comma-separated counter names (default: all)")
    parser.add_argument("--filter", default=None, help="only benchmarks whose run name matches this regex")
    parser.add_argument("--context", action="store_true", help="also print the run's date, CPUs and load")
    args = parser.parse_args()
    with open(args.json) as f:
        data = json.load(f)

    rows = {}  # run name → {"mean": entry, "stddev": entry} or {"single": entry}
    order = []
    for b in data["benchmarks"]:
        name = b.get("run_name", b["name"])
        if args.filter and not re.search(args.filter, name):
            continue
        if name not in rows:
            rows[name] = {}
            order.append(name)
        kind = b.get("aggregate_name", "single") if b.get("run_type") == "aggregate" else "single"
        rows[name][kind] = b

    counters = args.counters.split(",") if args.counters else []
    if not counters:
        for name in order:
            entry = rows[name].get("mean") or rows[name].get("single")
            for key in entry:
                if key not in NOT_COUNTERS and key not in counters and isinstance(entry[key], (int, float)):
                    counters.append(key)

    context = data.get("context", {})
    if args.context:  # the run's date and load: for the record, not for docs/ (which hold no clock times)
        print(f"Run: {context.get('date', '?')}, {context.get('num_cpus', '?')} CPUs at "
              f"{context.get('mhz_per_cpu', '?')} MHz, load average {context.get('load_avg', '?')}\n")
    print("| benchmark | CPU ms | wall ms | " + " | ".join(counters) + " |")
    print("|---|---:|---:|" + "---:|" * len(counters))
    for name in order:
        r = rows[name]
        entry = r.get("mean") or r.get("single") or next(iter(r.values()))
        scale = SCALE_TO_MS[entry["time_unit"]]
        cpu = number(entry["cpu_time"] * scale)
        if "stddev" in r:
            cpu += " ± " + number(r["stddev"]["cpu_time"] * SCALE_TO_MS[r["stddev"]["time_unit"]])
        wall = number(entry["real_time"] * scale)
        values = [number(entry.get(c)) for c in counters]
        print(f"| `{name}` | {cpu} | {wall} | " + " | ".join(values) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
