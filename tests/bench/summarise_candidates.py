#!/usr/bin/env python3
"""Markdown tables for docs/benchmarks.md from bench_candidates' JSON output.

    bench_candidates --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
        --benchmark_out=candidates.json --benchmark_out_format=json
    python3 tests/bench/summarise_candidates.py candidates.json

Prints: mean CPU time per stage and size (with the standard deviation over the repetitions, and the mean wall time),
the ratios of candidate extraction to PCL's pipelines (same run; CPU and wall), the log-log slope of CPU time against
pixel count, and the accuracy counters. Every benchmark is single-threaded, so CPU time is the code's own cost;
wall time also holds what other processes on the machine took. Sub-stage rows are the wall-clock timers the
methods report themselves (PlaneCandidates::*_ms; steady_clock around each PCL step).
"""

import json
import math
import sys

SIZES = ["500x312", "707x441", "1000x624"]

# (benchmark, label, sub-stage counters shown as extra rows)
STAGES = [
    ("BM_Lift", "lift: uvdCloudFromDisparity", []),
    ("BM_MetricLift", "metric lift: metricCloudFromDisparity (input of the PCL rows)", []),
    ("BM_Sample", "sample: ValidPointSampler, 2000", []),
    ("BM_Normals", "normals: WindowNormalEstimation 5×5 at the 2000 samples", []),
    ("BM_CandidatesDefault", "**candidates `default`** (sample+normals+RANSAC+refit)",
     ["sample_ms", "normals_ms", "ransac_ms", "refit_ms"]),
    ("BM_CandidatesPaper", "**candidates `paper`** (sample+normals+RANSAC+support)",
     ["sample_ms", "normals_ms", "ransac_ms", "refit_ms"]),
    ("BM_PclOrganizedMultiPlane", "**PCL organised**: IntegralImageNormalEstimation + OMPS segment + refine",
     ["normals_ms", "segment_ms", "refine_ms"]),
    ("BM_PclSacNormalPlane", "**PCL iterated SACSegmentationFromNormals** (+ integral-image normals)",
     ["normals_ms", "sac_ms"]),
]

TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def load(path):
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        agg = b.get("aggregate_name")
        if agg not in ("mean", "stddev", "median"):
            continue
        runs.setdefault(b["run_name"], {})[agg] = b
    return data["context"], runs


def ms(run, clock="cpu_time"):
    """Time of one iteration in ms: CPU time by default (the code's own cost on a shared machine), or real_time."""
    return run[clock] * TO_MS[run["time_unit"]]


def fmt(x):
    if x >= 100:
        return f"{x:.0f}"
    if x >= 10:
        return f"{x:.1f}"
    return f"{x:.2f}"


def slope(points):
    """Least-squares slope of log(t) against log(pixels)."""
    xs = [math.log(p) for p, _ in points]
    ys = [math.log(t) for _, t in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx


def pixels(size):
    w, h = size.split("x")
    return int(w) * int(h)


def main(path):
    context, runs = load(path)
    print(f"Run: {context.get('date', '?')}, {context.get('num_cpus', '?')} CPUs at {context.get('mhz_per_cpu', '?')} MHz, "
          f"load average {context.get('load_avg', '?')}\n")

    print("Mean CPU ms ± standard deviation over the repetitions (mean wall ms):\n")
    print("| stage | " + " | ".join(SIZES) + " |")
    print("|---|" + "---:|" * len(SIZES))
    for name, label, subs in STAGES:
        cells = []
        for size in SIZES:
            r = runs.get(f"{name}/{size}")
            cells.append(f"{fmt(ms(r['mean']))} ± {fmt(ms(r['stddev']))} ({fmt(ms(r['mean'], 'real_time'))})"
                         if r else "–")
        print(f"| {label} | " + " | ".join(cells) + " |")
        for sub in subs:
            cells = []
            for size in SIZES:
                r = runs.get(f"{name}/{size}")
                cells.append(fmt(r["mean"][sub]) if r and sub in r["mean"] else "–")
            print(f"| &nbsp;&nbsp;↳ {sub[:-3]} | " + " | ".join(cells) + " |")

    print("\nRatios of mean times, CPU (wall), same run; < 1 means candidate extraction is faster:\n")
    print("| ratio | " + " | ".join(SIZES) + " |")
    print("|---|" + "---:|" * len(SIZES))
    pairs = [
        ("BM_CandidatesDefault", "BM_PclOrganizedMultiPlane", "`default` / PCL organised (normals + OMPS)"),
        ("BM_CandidatesPaper", "BM_PclOrganizedMultiPlane", "`paper` / PCL organised (normals + OMPS)"),
        ("BM_CandidatesDefault", "BM_PclSacNormalPlane", "`default` / PCL iterated SAC (normals + SAC)"),
        ("BM_CandidatesPaper", "BM_PclSacNormalPlane", "`paper` / PCL iterated SAC (normals + SAC)"),
    ]
    for a, b, label in pairs:
        cells = []
        for size in SIZES:
            ra, rb = runs.get(f"{a}/{size}"), runs.get(f"{b}/{size}")
            cells.append(f"{ms(ra['mean']) / ms(rb['mean']):.3f} "
                         f"({ms(ra['mean'], 'real_time') / ms(rb['mean'], 'real_time'):.3f})" if ra and rb else "–")
        print(f"| {label} | " + " | ".join(cells) + " |")

    print("\nLog-log slope of mean CPU time (sub-stages: wall timers) against pixel count, least squares over the "
          "three sizes; 1 = linear:\n")
    print("| stage | slope |")
    print("|---|---:|")
    for name, label, subs in STAGES:
        pts = [(pixels(s), ms(runs[f"{name}/{s}"]["mean"])) for s in SIZES if f"{name}/{s}" in runs]
        if len(pts) >= 2:
            print(f"| {label} | {slope(pts):.2f} |")
        for sub in subs:
            pts = [(pixels(s), runs[f"{name}/{s}"]["mean"][sub]) for s in SIZES
                   if f"{name}/{s}" in runs and runs[f"{name}/{s}"]["mean"].get(sub, 0) > 0]
            if len(pts) >= 2:
                print(f"| &nbsp;&nbsp;↳ {sub[:-3]} | {slope(pts):.2f} |")

    print("\nAccuracy: smallest metric dihedral angle from each scored facade's exact plane to any found plane "
          "(mean / max over the scored facades, facades within 2°, planes found):\n")
    print("| method | " + " | ".join(SIZES) + " |")
    print("|---|" + "---|" * len(SIZES))
    for name, label, _ in STAGES:
        if not any(f"{name}/{s}" in runs and "angle_mean_deg" in runs[f"{name}/{s}"]["mean"] for s in SIZES):
            continue
        cells = []
        for size in SIZES:
            r = runs.get(f"{name}/{size}")
            if not r or "angle_mean_deg" not in r["mean"]:
                cells.append("–")
                continue
            m = r["mean"]
            cells.append(f"{m['angle_mean_deg']:.2f}° / {m['angle_max_deg']:.2f}°, "
                         f"{m['within_2deg']:.0f} of {m['facades']:.0f}, {m['planes']:.0f} planes")
        print(f"| {label} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
