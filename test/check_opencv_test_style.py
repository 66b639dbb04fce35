#!/usr/bin/env python3
"""The module's tests build inside OpenCV too (opencv_test_ld, opencv_perf_ld: ocv_define_module
globs modules/ld/test/**.cpp and modules/ld/perf/**.cpp), where only the standalone build runs
them day to day. This checks, without OpenCV's sources, what that build needs of them:
- every test/test_*.cpp includes "test_precomp.hpp" first, puts its tests in namespace
  opencv_test and includes no <gtest/gtest.h> of its own;
- no bare norm( in them: OpenCV's ts reserves the name (cvtest::norm), write cv::norm;
- the only main() under test/ is test_main.cpp's, but for test/synthetic/make_*.cpp (programs that
  modules/ld/CMakeLists.txt keeps out of opencv_test_ld);
- every perf/*.cpp includes "perf_precomp.hpp" first.
Usage: check_opencv_test_style.py MODULE_DIR (modules/ld)."""
import pathlib
import re
import sys


def first_include(text):
    m = re.search(r'^\s*#\s*include\s+([<"][^>"]+[>"])', text, re.M)
    return m.group(1) if m else None


def main():
    module = pathlib.Path(sys.argv[1])
    problems = []
    for f in sorted((module / "test").rglob("*.cpp")):
        text = f.read_text(encoding="utf-8")
        rel = f.relative_to(module)
        if re.search(r'^\s*int\s+main\s*\(', text, re.M) and f.name != "test_main.cpp" \
                and not (f.parent.name == "synthetic" and f.name.startswith("make_")):
            problems.append(f"{rel}: a main() of its own (opencv_test_ld has test_main.cpp's)")
        if f.parent != module / "test" or not f.name.startswith("test_"):
            continue
        if first_include(text) != '"test_precomp.hpp"':
            problems.append(f'{rel}: the first include is not "test_precomp.hpp"')
        if f.name != "test_main.cpp" and "namespace opencv_test" not in text:
            problems.append(f"{rel}: no namespace opencv_test")
        if re.search(r'#\s*include\s+<gtest/gtest\.h>', text):
            problems.append(f"{rel}: includes <gtest/gtest.h> (test_precomp.hpp chooses the framework)")
        for n, line in enumerate(text.splitlines(), 1):
            if re.search(r'(?<![:\w.>])norm\(', line.split("//")[0]):
                problems.append(f"{rel}:{n}: bare norm( (write cv::norm: OpenCV's ts reserves norm)")
    for f in sorted((module / "perf").rglob("*.cpp")):
        if first_include(f.read_text(encoding="utf-8")) != '"perf_precomp.hpp"':
            problems.append(f'{f.relative_to(module)}: the first include is not "perf_precomp.hpp"')
    for p in problems:
        print(p)
    print(f"{len(problems)} problem(s)" if problems else "the tests build inside OpenCV's test framework")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
