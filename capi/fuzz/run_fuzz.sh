#!/bin/sh
# Builds the libFuzzer harness of ld's C API (clang, ASan + UBSan, the core instrumented too) and
# runs it for SECONDS (default 60). The corpus persists in $LD_FUZZ_DIR/corpus between runs; any
# crashing input lands in $LD_FUZZ_DIR/artifacts and the script exits non-zero.
#
#   capi/fuzz/run_fuzz.sh 600
#   LD_FUZZ_DIR=/tmp/ldfuzz LD_FUZZ_JOBS=2 capi/fuzz/run_fuzz.sh 300
#   LD_FUZZ_ARGS="-len_control=0 -max_len=4096" capi/fuzz/run_fuzz.sh 600   # extra libFuzzer flags
#
# Needs clang and its fuzzer runtime (Debian: apt-get install clang libclang-rt-14-dev).
set -eu
SECONDS_TO_RUN=${1:-60}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
DIR=${LD_FUZZ_DIR:-$ROOT/build-fuzz}
JOBS=${LD_FUZZ_JOBS:-1}
CLANG=${CLANG:-clang}
CLANGXX=${CLANGXX:-clang++}
command -v "$CLANG" >/dev/null || { echo "run_fuzz.sh: $CLANG not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }

SAN="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
# Ceres, tests, samples and benchmarks add nothing reachable from the C API's fuzzing.
cmake -S "$ROOT" -B "$DIR/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER="$CLANG" -DCMAKE_CXX_COMPILER="$CLANGXX" \
  -DCMAKE_C_FLAGS="$SAN" -DCMAKE_CXX_FLAGS="$SAN" \
  -DLD_CAPI_FUZZ=ON -DLD_WITH_CERES=OFF -DLD_BUILD_TESTS=OFF -DLD_BUILD_SAMPLES=OFF -DLD_BUILD_PERF=OFF >/dev/null
cmake --build "$DIR/build" --target ld_capi_fuzz -j2

mkdir -p "$DIR/corpus" "$DIR/artifacts" "$DIR/seeds"
# The merged corpus of past runs (capi/fuzz/seeds.bin, length-prefixed records) seeds this one;
# new inputs go to $DIR/corpus. To refresh the seeds after a run, merge and repack:
#   ld_capi_fuzz -merge=1 NEWDIR $DIR/corpus $DIR/seeds, then pack NEWDIR as seeds.bin is packed.
if command -v python3 >/dev/null; then
  python3 - "$ROOT/capi/fuzz/seeds.bin" "$DIR/seeds" <<'PY'
import os, struct, sys
data = open(sys.argv[1], "rb").read()
i = n = 0
while i + 4 <= len(data):
    (size,) = struct.unpack_from("<I", data, i)
    with open(os.path.join(sys.argv[2], "seed-%05d" % n), "wb") as f:
        f.write(data[i + 4:i + 4 + size])
    i += 4 + size
    n += 1
PY
fi
# OpenCV's own thread pool would multiply the cores a run takes; one thread keeps runs comparable.
export OPENCV_FOR_THREADS_NUM=1
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
set +e
if [ "$JOBS" -gt 1 ]; then
  "$DIR/build/bin/ld_capi_fuzz" -max_total_time="$SECONDS_TO_RUN" -timeout=30 -rss_limit_mb=4096 \
    -max_len=20000 -print_final_stats=1 -artifact_prefix="$DIR/artifacts/" -jobs="$JOBS" -workers="$JOBS" \
    ${LD_FUZZ_ARGS:-} "$DIR/corpus" "$DIR/seeds"
else
  "$DIR/build/bin/ld_capi_fuzz" -max_total_time="$SECONDS_TO_RUN" -timeout=30 -rss_limit_mb=4096 \
    -max_len=20000 -print_final_stats=1 -artifact_prefix="$DIR/artifacts/" ${LD_FUZZ_ARGS:-} "$DIR/corpus" "$DIR/seeds"
fi
rc=$?
set -e
if ls "$DIR/artifacts"/* >/dev/null 2>&1; then
  echo "run_fuzz.sh: findings in $DIR/artifacts:" >&2
  ls -l "$DIR/artifacts" >&2
fi
exit $rc
