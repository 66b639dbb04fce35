#!/usr/bin/env python3
"""Markdown tables from a Google Benchmark JSON run of ld_perf and the peak-memory measurements of
run_benchmarks.sh: the performance targets (met or not), the growth with image size, and every
benchmark with its median, spread and pixels per second.

usage: bench_table.py BENCH.json MEMORY_DIR [LOAD_BEFORE LOAD_AFTER]
"""
import json
import os
import re
import statistics
import sys

# The targets (2-core machine, Release build).
# BM_Estimate runs the default coarse-to-fine search of p (fastSearch = true), BM_EstimateExhaustive
# the paper's exhaustive one.
TARGETS_MS = {
    "BM_Estimate/-1": ("estimate on building.png, median (default search)", 60.0),
    "BM_EstimateExhaustive/-1": ("estimate on building.png, median (exhaustive search)", 60.0),
    "BM_Estimate/2": ("estimate at 1920x1080 (default search)", 120.0),
    "BM_EstimateExhaustive/2": ("estimate at 1920x1080 (exhaustive)", 120.0),
    "BM_Estimate/4": ("estimate at 6000x4000, 24 MP (default search)", 1500.0),
    "BM_EstimateExhaustive/4": ("estimate at 6000x4000, 24 MP (exhaustive)", 1500.0),
}
MAP_TARGET_MS = 10.0          # map creation at 1920x1080
REMAP_RATIO_TARGET = 1.1      # undistortion with precomputed maps vs cv::remap
RSS_TARGETS_MB = {"building.png": 120.0, "6000x4000": 1500.0}
SIZE_NAMES = ["0.3 MP (640x480)", "0.76 MP (1072x712)", "2 MP (1920x1080)", "8 MP (3840x2160)", "24 MP (6000x4000)"]


def load_runs(path):
    """name -> list of per-repetition entries (iterations only; aggregates are recomputed)."""
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        if b.get("error_occurred"):
            runs.setdefault(b.get("run_name", b["name"]), []).append({"error": b.get("error_message", "error")})
            continue
        runs.setdefault(b.get("run_name", b["name"]), []).append(b)
    return data.get("context", {}), runs


def to_ms(entry):
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[entry.get("time_unit", "ns")]
    return entry["real_time"] * scale


def summary(entries):
    ok = [e for e in entries if "error" not in e]
    if not ok:
        return None
    times = [to_ms(e) for e in ok]
    last = ok[-1]
    return {
        "median": statistics.median(times),
        "min": min(times),
        "max": max(times),
        "n": len(times),
        "label": last.get("label", ""),
        "counters": {k: v for k, v in last.items() if k not in (
            "name", "run_name", "run_type", "repetitions", "repetition_index", "threads", "iterations",
            "real_time", "cpu_time", "time_unit", "label", "family_index", "per_family_instance_index",
            "aggregate_name", "aggregate_unit")},
    }


def base_name(run_name):
    return run_name.replace("/real_time", "")


def fmt_ms(x):
    return "%.1f" % x if x >= 10 else "%.2f" % x


def read_rss(memdir):
    """case -> (peak RSS in MB, wall seconds) from the /usr/bin/time -v outputs."""
    out = {}
    if not os.path.isdir(memdir):
        return out
    for f in sorted(os.listdir(memdir)):
        if not f.endswith(".time"):
            continue
        text = open(os.path.join(memdir, f)).read()
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", text)
        w = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): ([\d:.]+)", text)
        if not m:
            continue
        secs = 0.0
        if w:
            for part in w.group(1).split(":"):
                secs = secs * 60 + float(part)
        out[f[:-5]] = (int(m.group(1)) / 1024.0, secs)
    return out


def main():
    bench_json, memdir = sys.argv[1], sys.argv[2]
    loads = sys.argv[3:5]
    context, runs = load_runs(bench_json)
    stats = {base_name(k): summary(v) for k, v in runs.items()}
    rss = read_rss(memdir)
    p = print

    p("Machine: %s CPUs at %s MHz; %s; load average %s before, %s after the run." % (
        context.get("num_cpus", "?"), context.get("mhz_per_cpu", "?"), context.get("date", ""),
        loads[0] if loads else "?", loads[1] if len(loads) > 1 else "?"))
    p("Each figure is the median of %s repetitions (wall time); the spread is min-max over them." %
      max((s["n"] for s in stats.values() if s), default=0))
    p("")

    p("### Targets")
    p("")
    p("| target | figure | limit | met |")
    p("| --- | --- | --- | --- |")
    for key, (what, limit) in TARGETS_MS.items():
        s = stats.get(key)
        if s:
            p("| %s | %s ms (%s-%s) | <= %g ms | %s |" % (what, fmt_ms(s["median"]), fmt_ms(s["min"]), fmt_ms(s["max"]),
                                                      limit, "yes" if s["median"] <= limit else "**no**"))
    for case, limit in RSS_TARGETS_MB.items():
        if case in rss:
            p("| peak RSS of `ld_correct %s --json -` | %.0f MB | <= %g MB | %s |" % (
                case if case.endswith(".png") else "<%s scene>" % case, rss[case][0], limit,
                "yes" if rss[case][0] <= limit else "**no**"))
    m = stats.get("BM_Stage4_InitMap/1/5")
    if m:
        p("| map creation at 1920x1080 (CV_32FC1) | %s ms | <= %g ms | %s |" % (
            fmt_ms(m["median"]), MAP_TARGET_MS, "yes" if m["median"] <= MAP_TARGET_MS else "**no**"))
    for t, tname in ((5, "CV_32FC1"), (11, "CV_16SC2")):
        a, b = stats.get("BM_Stage4_RemapLdMaps/1/%d" % t), stats.get("BM_Stage4_RemapOpenCVMaps/1/%d" % t)
        if a and b:
            r = a["median"] / b["median"]
            p("| undistortion with precomputed maps (1920x1080 BGR, %s) vs cv::remap | %.2fx (%s vs %s ms) | <= %.1fx | %s |"
              % (tname, r, fmt_ms(a["median"]), fmt_ms(b["median"]), REMAP_RATIO_TARGET,
                 "yes" if r <= REMAP_RATIO_TARGET else "**no**"))
    p("")

    p("### Growth with image size (rendered facade, p = 1.23)")
    p("")
    stages = [("BM_Stage1_Edges", "edges"), ("BM_Stage2_HoughFast", "Hough (default search)"),
              ("BM_Stage2_HoughExhaustive", "Hough (exhaustive)"), ("BM_Stage2_Association", "association"),
              ("BM_Stage3_NewtonRound", "one Newton round"), ("BM_Estimate", "estimate (default search)"),
              ("BM_EstimateExhaustive", "estimate (exhaustive)")]
    p("| stage | " + " | ".join(SIZE_NAMES) + " |")
    p("| --- |" + " --- |" * len(SIZE_NAMES))
    for key, what in stages:
        cells = []
        for i in range(len(SIZE_NAMES)):
            s = stats.get("%s/%d" % (key, i))
            if s:
                pps = s["counters"].get("px_per_s")
                cells.append("%s ms, %.1f Mpx/s" % (fmt_ms(s["median"]), pps / 1e6) if pps else fmt_ms(s["median"]) + " ms")
            else:
                cells.append("-")
        p("| %s | %s |" % (what, " | ".join(cells)))
    p("")
    p("Linear growth in pixels shows as a constant Mpx/s along a row.")
    p("")

    if rss:
        p("### Peak memory of ld_correct (`/usr/bin/time -v`, `--json -`)")
        p("")
        p("| input | peak RSS | wall time |")
        p("| --- | --- | --- |")
        for case, (mb, secs) in sorted(rss.items(), key=lambda kv: kv[1][0]):
            p("| %s | %.0f MB | %.2f s |" % (case, mb, secs))
        p("")

    p("### Every benchmark")
    p("")
    p("| benchmark | input | median ms | spread ms | Mpx/s | counters |")
    p("| --- | --- | --- | --- | --- | --- |")
    for key in sorted(stats, key=lambda k: (k.split("/")[0], [int(x) if x.lstrip("-").isdigit() else 0 for x in k.split("/")[1:]])):
        s = stats[key]
        if not s:
            errs = [e["error"] for e in runs.get(key, runs.get(key + "/real_time", [])) if "error" in e]
            p("| %s | | skipped | | | %s |" % (key, errs[0] if errs else ""))
            continue
        c = dict(s["counters"])
        pps = c.pop("px_per_s", None)
        c.pop("Mpx", None)
        extra = ", ".join("%s=%s" % (k, ("%.4g" % v) if isinstance(v, float) else v) for k, v in sorted(c.items()))
        p("| %s | %s | %s | %s-%s | %s | %s |" % (key, s["label"], fmt_ms(s["median"]), fmt_ms(s["min"]), fmt_ms(s["max"]),
                                               "%.1f" % (pps / 1e6) if pps else "", extra))


if __name__ == "__main__":
    main()
