#!/usr/bin/env bash
# Runs ld's benchmarks (bin/ld_perf) and writes their Markdown tables: the performance targets,
# the growth with image size, every benchmark's median, spread and pixels per second, and the
# peak memory of ld_correct measured with /usr/bin/time -v.
#
#   modules/ld/bench/run_benchmarks.sh [BUILD_DIR] [OUTPUT.md]
#
# BUILD_DIR defaults to build (a Release build with ld_perf, ld_perf_scene and ld_correct);
# OUTPUT.md to stdout. Environment:
#   LD_TEST_DATA          folder holding building.png (the building.png rows are skipped without it)
#   LD_BENCH_REPETITIONS  repetitions of each benchmark, the median is reported (default 5)
#   LD_BENCH_FILTER       regex of the benchmarks to run (default: all)
#   LD_BENCH_MIN_TIME     --benchmark_min_time per repetition in seconds (default 0.2)
#   LD_BENCH_MEMORY       sizes of rendered scenes whose ld_correct peak RSS is measured
#                         (default "1920x1080 6000x4000"; empty: none)
# Other processes on the machine make the figures noisy: the load average before and after the
# run goes into the output, and repeating the run when it was high is the remedy.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
out=${2:-/dev/stdout}
reps=${LD_BENCH_REPETITIONS:-5}
filter=${LD_BENCH_FILTER:-.}
mintime=${LD_BENCH_MIN_TIME:-0.2}
memory=${LD_BENCH_MEMORY-"1920x1080 6000x4000"}
bin="$build/bin"
[ -x "$bin/ld_perf" ] || { echo "run_benchmarks.sh: $bin/ld_perf not found (configure with LD_BUILD_PERF=ON and libbenchmark-dev)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
load() { cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?"; }

before=$(load)
"$bin/ld_perf" --benchmark_repetitions="$reps" --benchmark_min_time="$mintime" \
    --benchmark_filter="$filter" --benchmark_out="$tmp/bench.json" --benchmark_out_format=json >&2

mkdir -p "$tmp/memory"
if [ -x /usr/bin/time ] && [ -x "$bin/ld_correct" ]; then
    measure() { # NAME IMAGE
        /usr/bin/time -v "$bin/ld_correct" "$2" --json - > "$tmp/memory/$1.json" 2> "$tmp/memory/$1.time" ||
            echo "run_benchmarks.sh: ld_correct failed on $2 (see $tmp/memory/$1.time)" >&2
    }
    if [ -n "${LD_TEST_DATA:-}" ] && [ -f "$LD_TEST_DATA/building.png" ]; then
        measure building.png "$LD_TEST_DATA/building.png"
    fi
    for size in $memory; do
        if [ -x "$bin/ld_perf_scene" ] && "$bin/ld_perf_scene" "$size" "$tmp/scene_$size.png"; then
            measure "$size" "$tmp/scene_$size.png"
        fi
    done
else
    echo "run_benchmarks.sh: /usr/bin/time (apt-get install time) or $bin/ld_correct missing: no memory figures" >&2
fi
after=$(load)

python3 "$here/bench_table.py" "$tmp/bench.json" "$tmp/memory" "$before" "$after" > "$out"
