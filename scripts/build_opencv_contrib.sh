#!/usr/bin/env bash
# Builds a minimal OpenCV 4.x from source with ld as an extra module (OPENCV_EXTRA_MODULES_PATH)
# and its Python bindings, with OpenCV's test framework on (BUILD_TESTS, BUILD_PERF_TESTS), runs the
# module's accuracy tests (opencv_test_ld) and a short run of its performance tests (opencv_perf_ld),
# then checks the generated cv2.ld functions from Python. Any failure fails the script.
#
#   scripts/build_opencv_contrib.sh            # work dir: build-contrib/ at the top of ld
#   LD_CONTRIB_WORK=/tmp/x JOBS=2 scripts/build_opencv_contrib.sh
#   OPENCV_SRC=/path/to/opencv-4.x scripts/build_opencv_contrib.sh   # an unpacked source tree
#
#   scripts/build_opencv_contrib.sh --print-deb-src   # only print the deb-src lines it would use
#
# The tests' real photographs (building.png, ...) are read from LD_TEST_DATA, by default the
# shared/data folder beside ld's checkout when there is one; OPENCV_TEST_DATA_PATH/ld is read when
# LD_TEST_DATA is unset (OpenCV's convention). Without either the photograph tests skip, saying so.
# LD_CONTRIB_TEST_FILTER (a --gtest_filter) narrows opencv_test_ld.
#
# The source is Debian's opencv source package (the same 4.6 that libopencv-dev is built from),
# fetched with a private apt source list so that the machine's apt configuration is left alone.
# The script carries no archive address: the deb-src lines of that list are derived from the
# machine's own apt sources (derive_deb_src below), so that the mirror, proxy or snapshot they
# name is the one used. Both formats are read: one-line (sources.list, sources.list.d/*.list) and
# deb822 (sources.list.d/*.sources: Types, URIs, Suites, Components, Signed-By, ...). Every deb or
# deb-src entry whose suite is the Debian suite in use (VERSION_CODENAME in /etc/os-release, e.g.
# bookworm) or its -updates / -security variant becomes a deb-src line with the entry's options
# ([signed-by=...]). The private list and a private lists dir are given to apt-get with -o; the
# machine's apt.conf (proxy, auth) still applies. LD_APT_ETC (default /etc/apt) and LD_OS_RELEASE
# (default /etc/os-release) read another configuration, for tests. When no line can be derived
# the script says so and stops: OPENCV_SRC=/path/to/opencv-4.x (an unpacked OpenCV 4.x source
# tree, e.g. from `apt-get source opencv` on another machine) skips the download.
# The PyPI sdist of opencv-python is not used: its current releases are OpenCV 5.
#
# Only core, imgproc, imgcodecs, calib3d (and what calib3d needs: features2d, flann), python3,
# ts (OpenCV's test framework, and what it needs: videoio, highgui, here with no backends) and ld
# are built, statically, only ld's tests among OpenCV's (OPENCV_BUILD_TEST_MODULES_LIST), so that the cv2 module carries everything and cannot pick up the
# system's OpenCV libraries at run time. It takes 30-60 minutes on 2 cores. Re-running reuses
# the download and the build.
set -euo pipefail

# Prints one deb-src line for each URI and suite of the apt sources under LD_APT_ETC that is of
# type deb or deb-src and whose suite is VERSION_CODENAME of LD_OS_RELEASE or its -updates /
# -security variant, in apt's reading order, without duplicates. When there is none, says what to
# do instead on stderr and returns 1.
derive_deb_src() {
    local etc="${LD_APT_ETC:-/etc/apt}" osr="${LD_OS_RELEASE:-/etc/os-release}" codename="" f lines=""
    local files=()
    if [ -r "$osr" ]; then codename="$(. "$osr" && echo "${VERSION_CODENAME:-}")"; fi
    [ -f "$etc/sources.list" ] && files+=("$etc/sources.list")
    for f in "$etc"/sources.list.d/*; do   # one glob: apt reads the parts in name order
        case "$f" in *.list | *.sources) [ -f "$f" ] && files+=("$f") ;; esac
    done
    if [ -n "$codename" ] && [ ${#files[@]} -gt 0 ]; then
        lines="$(awk -v cn="$codename" '
            function trim(s) { gsub(/^[ \t]+|[ \t]+$/, "", s); return s }
            function wanted(s) { return s == cn || s == cn "-updates" || s == cn "-security" }
            function emit(opts, uri, suite, comps,   l) {
                if (!wanted(suite)) return
                l = "deb-src " (opts != "" ? "[" opts "] " : "") uri " " suite (comps != "" ? " " comps : "")
                if (!(l in seen)) { seen[l] = 1; print l }
            }
            # deb822 stanza in f[]: field names lower-cased, continuation lines joined with "\n"
            function flush(   types, opts, k, o, v, nu, ns, u, s, i, j) {
                if (!instanza) return
                instanza = 0
                key = ""
                types = " " f["types"] " "
                if (tolower(f["enabled"]) != "no" && types ~ /[ \t]deb(-src)?[ \t]/) {
                    opts = ""
                    for (i = 1; i <= nfield; i++) {
                        k = field[i]
                        if (!(k in f)) continue
                        o = (k == "architectures") ? "arch" : (k == "languages") ? "lang" : (k == "targets") ? "target" : k
                        v = f[k]
                        if (v ~ /\n/) {   # an inline key block has no one-line form
                            printf "skipping a stanza of %s: its %s is not one line\n", file, k > "/dev/stderr"
                            delete f; return
                        }
                        gsub(/[ \t]+/, ",", v)
                        opts = opts (opts != "" ? " " : "") o "=" v
                    }
                    nu = split(trim(f["uris"]), u, /[ \t]+/)
                    ns = split(trim(f["suites"]), s, /[ \t]+/)
                    for (i = 1; i <= nu; i++) for (j = 1; j <= ns; j++) emit(opts, u[i], s[j], trim(f["components"]))
                }
                delete f
            }
            BEGIN {   # the deb822 fields that have a one-line option, in the order they are written
                nfield = split("signed-by trusted architectures languages targets check-valid-until" \
                               " valid-until-min valid-until-max check-date date-max-future inrelease-path" \
                               " allow-insecure allow-weak allow-downgrade-to-insecure pdiffs by-hash snapshot", field, " ")
            }
            FNR == 1 { flush(); file = FILENAME; deb822 = FILENAME ~ /\.sources$/ }
            deb822 {
                if ($0 ~ /^#/) next
                if ($0 ~ /^[ \t]*$/) { flush(); next }
                if ($0 ~ /^[ \t]/) { if (key != "") f[key] = f[key] "\n" trim($0); next }
                i = index($0, ":")
                if (i == 0) next
                key = tolower(trim(substr($0, 1, i - 1)))
                f[key] = trim(substr($0, i + 1))
                instanza = 1
                next
            }
            {
                line = $0
                sub(/#.*/, "", line)   # as apt does: "#" starts a comment anywhere on the line
                line = trim(line)
                if (line !~ /^deb(-src)?[ \t]/) next
                sub(/^deb(-src)?[ \t]+/, "", line)
                opts = ""
                if (substr(line, 1, 1) == "[") {
                    i = index(line, "]")
                    if (i == 0) next
                    opts = trim(substr(line, 2, i - 2))
                    gsub(/[ \t]+/, " ", opts)
                    line = trim(substr(line, i + 1))
                    if ((" " opts " ") ~ / enabled=no /) next
                }
                n = split(line, w, /[ \t]+/)
                if (n < 2) next
                comps = ""
                for (i = 3; i <= n; i++) comps = comps (i > 3 ? " " : "") w[i]
                emit(opts, w[1], w[2], comps)
            }
            END { flush() }' "${files[@]}")"
    fi
    if [ -z "$lines" ]; then
        cat >&2 <<EOF
No deb-src line could be derived from the apt sources in $etc (sources.list,
sources.list.d/*.list, sources.list.d/*.sources): none is of type deb or deb-src for the Debian
suite '${codename:-?}' (VERSION_CODENAME in $osr), its -updates or its -security suite.
Configure such a source in apt, or unpack an OpenCV 4.x source tree (for example the output of
'apt-get source opencv' on a machine that has one) and point the script at it, which skips the
download:
    OPENCV_SRC=/path/to/opencv-4.x $0
EOF
        return 1
    fi
    printf '%s\n' "$lines"
}

if [ "${1:-}" = "--print-deb-src" ]; then
    derive_deb_src
    exit
elif [ $# -gt 0 ]; then
    echo "usage: $0 [--print-deb-src]   (settings: see the header of this script)" >&2
    exit 2
fi

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${LD_CONTRIB_WORK:-$ROOT/build-contrib}"
JOBS="${JOBS:-2}"
# Debian's python3 and numpy: OpenCV 4.6's bindings predate numpy 2, which a python3 from
# elsewhere on PATH (pyenv, venv) may carry.
PYTHON="${LD_CONTRIB_PYTHON:-/usr/bin/python3}"
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi

step() { printf '\n=== %s\n' "$*"; }

mkdir -p "$WORK"
export DEBIAN_FRONTEND=noninteractive

step "tools"
need=()
command -v dpkg-source >/dev/null || need+=(dpkg-dev)
command -v cmake >/dev/null || need+=(cmake)
command -v g++ >/dev/null || need+=(g++)
[ -x "$PYTHON" ] || need+=(python3)
[ -x "$PYTHON" ] && "$PYTHON" -c 'import numpy' 2>/dev/null || need+=(python3-numpy)
[ -x "$PYTHON" ] && "$PYTHON" -c 'import sysconfig, os, sys; sys.exit(not os.path.exists(os.path.join(sysconfig.get_paths()["include"], "Python.h")))' 2>/dev/null || need+=(python3-dev)
dpkg -s libpng-dev >/dev/null 2>&1 || need+=(libpng-dev)
dpkg -s libjpeg-dev >/dev/null 2>&1 || need+=(libjpeg-dev)
dpkg -s zlib1g-dev >/dev/null 2>&1 || need+=(zlib1g-dev)
if [ ${#need[@]} -gt 0 ]; then
    echo "installing: ${need[*]}"
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi
"$PYTHON" -c 'import numpy, sys; print("python", sys.version.split()[0], "numpy", numpy.__version__)'

SRC="${OPENCV_SRC:-}"
if [ -z "$SRC" ]; then
    step "OpenCV source (Debian source package)"
    SRC="$(ls -d "$WORK"/src/opencv-4.* 2>/dev/null | head -n1 || true)"
    if [ -z "$SRC" ] || [ ! -f "$SRC/CMakeLists.txt" ]; then
        apt_dir="$WORK/apt"
        mkdir -p "$apt_dir/lists/partial" "$WORK/src"
        derive_deb_src > "$apt_dir/sources.list" || exit 1
        sed 's/^/  /' "$apt_dir/sources.list"
        apt_opts=(-o "Dir::Etc::SourceList=$apt_dir/sources.list" -o "Dir::Etc::SourceParts=$apt_dir/none"
                  -o "Dir::State::Lists=$apt_dir/lists" -o "Debug::NoLocking=1")
        apt-get "${apt_opts[@]}" update -qq
        (cd "$WORK/src" && apt-get "${apt_opts[@]}" source -qq opencv)
        SRC="$(ls -d "$WORK"/src/opencv-4.* | head -n1)"
    fi
fi
[ -f "$SRC/CMakeLists.txt" ] || { echo "no OpenCV source tree at '$SRC'" >&2; exit 1; }
echo "source: $SRC"

step "configure"
BUILD="$WORK/build"
PREFIX="$WORK/install"
cmake -S "$SRC" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$PREFIX" \
    -DOPENCV_EXTRA_MODULES_PATH="$ROOT/modules" \
    -DBUILD_LIST=core,imgproc,imgcodecs,calib3d,features2d,flann,python3,ts,videoio,highgui,ld \
    -DBUILD_SHARED_LIBS=OFF -DENABLE_PIC=ON \
    -DBUILD_opencv_python3=ON -DBUILD_opencv_python2=OFF -DPYTHON3_EXECUTABLE="$PYTHON" \
    -DPYTHON3_NUMPY_INCLUDE_DIRS="$("$PYTHON" -c 'import numpy; print(numpy.get_include())')" \
    -DOPENCV_PYTHON3_INSTALL_PATH=python -DOPENCV_SKIP_PYTHON_LOADER=OFF \
    -DBUILD_TESTS=ON -DBUILD_PERF_TESTS=ON \
    -DOPENCV_BUILD_TEST_MODULES_LIST=ld -DOPENCV_BUILD_PERF_TEST_MODULES_LIST=ld -DINSTALL_TESTS=OFF -DBUILD_EXAMPLES=OFF -DBUILD_opencv_apps=OFF \
    -DBUILD_DOCS=OFF -DBUILD_JAVA=OFF -DBUILD_opencv_java_bindings_generator=OFF \
    -DBUILD_opencv_js_bindings_generator=OFF -DBUILD_opencv_objc_bindings_generator=OFF \
    -DENABLE_PRECOMPILED_HEADERS=OFF -DCPU_DISPATCH= \
    -DWITH_IPP=OFF -DWITH_ITT=OFF -DWITH_OPENCL=OFF -DWITH_VA=OFF -DWITH_VA_INTEL=OFF -DWITH_LAPACK=OFF \
    -DWITH_EIGEN=OFF -DWITH_TBB=OFF -DWITH_OPENMP=OFF -DWITH_PROTOBUF=OFF -DWITH_ADE=OFF -DWITH_QUIRC=OFF \
    -DWITH_GTK=OFF -DWITH_QT=OFF -DWITH_FFMPEG=OFF -DWITH_GSTREAMER=OFF -DWITH_V4L=OFF -DWITH_1394=OFF \
    -DWITH_TIFF=OFF -DWITH_WEBP=OFF -DWITH_OPENEXR=OFF -DWITH_JASPER=OFF -DWITH_OPENJPEG=OFF \
    -DWITH_IMGCODEC_HDR=OFF -DWITH_IMGCODEC_SUNRASTER=OFF -DWITH_IMGCODEC_PXM=ON -DWITH_IMGCODEC_PFM=OFF \
    -DWITH_PNG=ON -DBUILD_PNG=OFF -DWITH_JPEG=ON -DBUILD_JPEG=OFF -DBUILD_ZLIB=OFF \
    > "$WORK/configure.log" 2>&1 || { tail -n 40 "$WORK/configure.log"; exit 1; }
grep -E "To be built|Python 3:|Interpreter|numpy|install path|Extra modules" -A0 "$WORK/configure.log" || true
if ! grep -E "To be built:.* ld( |$)" "$WORK/configure.log" >/dev/null; then
    echo "the ld module is not among the modules to build: see $WORK/configure.log" >&2
    exit 1
fi

step "build (-j$JOBS; log: $WORK/build.log)"
start=$(date +%s)
cmake --build "$BUILD" -j"$JOBS" > "$WORK/build.log" 2>&1 || { grep -E "error|Error" "$WORK/build.log" | head -n 40; tail -n 20 "$WORK/build.log"; exit 1; }
cmake --install "$BUILD" > "$WORK/install.log" 2>&1 || { tail -n 20 "$WORK/install.log"; exit 1; }
echo "built and installed in $(( $(date +%s) - start )) s into $PREFIX"

for t in opencv_test_ld opencv_perf_ld; do
    [ -x "$BUILD/bin/$t" ] || { echo "$t was not built: see $WORK/configure.log (ts among the modules? BUILD_TESTS?)" >&2; exit 1; }
done
if [ -z "${LD_TEST_DATA:-}" ] && [ -z "${OPENCV_TEST_DATA_PATH:-}" ] && [ -d "$ROOT/../shared/data" ]; then
    export LD_TEST_DATA="$(cd "$ROOT/../shared/data" && pwd)"
fi
echo "test data: LD_TEST_DATA=${LD_TEST_DATA:-} OPENCV_TEST_DATA_PATH=${OPENCV_TEST_DATA_PATH:-}"

# Runs the test program $1 of the build with the arguments after $3, its output in $WORK/$2; on a
# failure shows what failed and stops the script, else shows the lines that match $3.
run_tests() {
    local program="$1" log="$WORK/$2" summary="$3"
    shift 3
    if ! "$BUILD/bin/$program" "$@" > "$log" 2>&1; then
        grep -E "^\[  FAILED  \]|Failure|error" "$log" | head -n 40
        tail -n 5 "$log"
        echo "$program failed: see $log" >&2
        exit 1
    fi
    grep -E "$summary" "$log" || true
}

step "accuracy tests: opencv_test_ld (log: $WORK/test_ld.log)"
test_args=()
[ -n "${LD_CONTRIB_TEST_FILTER:-}" ] && test_args+=(--gtest_filter="$LD_CONTRIB_TEST_FILTER")
run_tests opencv_test_ld test_ld.log "^\[==========\]|^\[  PASSED  \]|^\[ SKIPSTAT \]" ${test_args[@]+"${test_args[@]}"}

step "performance tests: opencv_perf_ld, a short run (log: $WORK/perf_ld.log)"
run_tests opencv_perf_ld perf_ld.log "^\[       OK \]|^\[==========\]|^\[  PASSED  \]" \
    --perf_min_samples=3 --perf_force_samples=3 --perf_time_limit=1

step "Python: cv2.ld"
PYDIR="$PREFIX/python"
[ -d "$PYDIR/cv2" ] || { echo "no cv2 package under $PYDIR" >&2; exit 1; }
# Run from the work dir so that no other cv2 on sys.path's first entry can shadow this one.
cd "$WORK"
PYTHONPATH="$PYDIR" PYTHONNOUSERSITE=1 "$PYTHON" - <<'PY'
import sys
import numpy as np
import cv2

print("cv2", cv2.__version__, "from", cv2.__file__)
assert hasattr(cv2, "ld"), "cv2 has no ld submodule"
ld = cv2.ld
print("cv2.ld functions:", ", ".join(sorted(n for n in dir(ld) if not n.startswith("_"))))
failures = 0
checks = 0

def check(name, ok, detail=""):
    global failures, checks
    checks += 1
    print(("PASS " if ok else "FAIL ") + name + ((": " + detail) if detail else ""))
    failures += 0 if ok else 1

# DivisionModel.fromP and its conversions
# Static methods: cv2.ld.DivisionModel.fromP in newer generators, DivisionModel_fromP in all.
fromP = getattr(ld.DivisionModel, "fromP", None) or ld.DivisionModel_fromP
m = fromP(1.0, (640, 480))
r_max = ld.maxRadius((640, 480), ld.imageCenter((640, 480)))
check("DivisionModel.fromP / toP", abs(m.toP(r_max) - 1.0) < 1e-12, "k1 = %.6g, p = %.6f" % (m.k1, m.toP(r_max)))
check("DivisionModel fields", abs(m.center[0] - 319.5) < 1e-12 and abs(m.center[1] - 239.5) < 1e-12,
      "center = (%g, %g)" % tuple(m.center))

def distorted_scene(p, size=(640, 480), checkerboard=False):
    """Straight edges seen through the division model of p about the image centre, each pixel
    the mean of 3x3 samples of the scene at their corrected positions, D(x) = Scene(undistort(x)):
    a wall with a grid of windows, or a slightly turned checkerboard. (ld's own scene renderer is
    test scaffolding, not part of the module, so not in cv2.ld.)"""
    w, h = size
    cx, cy = (w - 1) / 2.0, (h - 1) / 2.0
    r_max = np.hypot(cx, cy)
    k1 = -p / ((1.0 + p) * r_max * r_max)
    total = np.zeros((h, w))
    for j in (-1, 0, 1):
        for i in (-1, 0, 1):
            x, y = np.meshgrid(np.arange(w) + i / 3.0 - cx, np.arange(h) + j / 3.0 - cy)
            g = 1.0 / (1.0 + k1 * (x * x + y * y))
            x, y = x * g + cx, y * g + cy
            if checkerboard:
                c, s = np.cos(0.1), np.sin(0.1)
                dark = (np.floor((c * x + s * y) / 48.0) + np.floor((c * y - s * x) / 48.0)) % 2 == 0
            else:
                u, v = x / 40.0 - np.floor(x / 40.0), y / 40.0 - np.floor(y / 40.0)
                dark = (u > 0.2) & (u < 0.75) & (v > 0.25) & (v < 0.8)
            total += np.where(dark, 40.0, 200.0)
    return np.round(total / 9.0).astype(np.uint8)

# a synthetic facade with a known p, estimated and corrected
img = distorted_scene(0.73)
model, report = ld.estimateDivisionModel(img, ld.EstimationParams())
p = model.pForImage((640, 480))
check("estimateDivisionModel", abs(p - 0.73) < 0.02,
      "p = %.4f (truth 0.73), p0 = %.2f, %d lines, E = %.4g px^2" % (p, report.p0, report.numLines, report.error))
check("EstimationReport.lines", len(report.lines) == report.numLines and len(report.lines[0].points) > 0,
      "%d lines, first has %d points" % (len(report.lines), len(report.lines[0].points)))
check("EstimationReport.houghScores", len(report.houghScores) == len(report.pValues) == 31)

fixed = ld.undistortDivision(img, model)
check("undistortDivision", fixed.shape == img.shape and fixed.dtype == img.dtype)
map1, map2 = ld.initUndistortDivisionMap(model, (640, 480), cv2.CV_32FC1)
check("initUndistortDivisionMap + cv2.remap",
      float(np.abs(cv2.remap(img, map1, map2, cv2.INTER_LINEAR).astype(float) - fixed.astype(float)).max()) <= 1.0)

pts = np.array([[[10.0, 20.0]], [[600.0, 400.0]]], np.float64)
und = ld.undistortPointsDivision(pts, model)
back = ld.distortPointsDivision(und, model)
check("undistortPointsDivision / distortPointsDivision", float(np.abs(back - pts).max()) < 1e-6)

e = ld.exportRationalModel(model, (640, 480))
check("exportRationalModel", e.distCoeffs.shape == (1, 8) and e.maxError < 0.05, "max error %.2g px" % e.maxError)
opencv_fixed = cv2.undistort(img, e.cameraMatrix, e.distCoeffs)
check("cv2.undistort with the exported coefficients",
      float(np.mean(np.abs(opencv_fixed.astype(float) - fixed.astype(float)))) < 2.0)

# joint estimation over several images of one camera
img2 = distorted_scene(0.73, checkerboard=True)
jmodel, jreport = ld.estimateDivisionModelJoint([img, img2], ld.EstimationParams())
jp = jmodel.pForImage((640, 480))
check("estimateDivisionModelJoint", abs(jp - 0.73) < 0.02 and len(jreport.images) == 2 and
      len(jreport.lineImage) == jreport.joint.numLines == sum(r.numLines for r in jreport.images),
      "p = %.4f from %d + %d lines" % (jp, jreport.images[0].numLines, jreport.images[1].numLines))
try:
    ld.estimateDivisionModelJoint([img, img[:240, :320].copy()], ld.EstimationParams())
    check("joint estimate refuses images of different sizes", False, "no exception")
except cv2.error as ex:
    check("joint estimate refuses images of different sizes", "same size" in str(ex))

# "no lines found" comes through as cv2.error
try:
    ld.estimateDivisionModel(np.full((120, 160), 128, np.uint8), ld.EstimationParams())
    check("no lines found", False, "no exception")
except cv2.error as ex:
    check("no lines found", "no lines found" in str(ex), str(ex).strip().splitlines()[-1])

print("%d passed, %d failed" % (checks - failures, failures))
sys.exit(1 if failures else 0)
PY
