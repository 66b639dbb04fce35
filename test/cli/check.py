"""Runs one command line of ld_correct / ld_video and checks what it did.

    check.py [--rc N] [--stderr REGEX]... [--no-stderr REGEX]... [--stdout REGEX]... [--json PATH|-] [--expect PYEXPR]...
             [--exists PATH]... [--absent PATH]... [--rmtree DIR]... [--tty] [--cwd DIR] -- COMMAND...

--json - parses the command's stdout as JSON (a PATH: that file), bound to `d` in each --expect
expression, which must be true; `files(glob)` lists matching files, `near(a, b, tol)` compares.
--tty runs the command under script(1) so that its stderr is a terminal. --absent removes a file
and --rmtree a folder before the command runs (outputs a rerun must make afresh).
"""
import argparse
import glob
import json
import os
import re
import shlex
import shutil
import struct
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rc", type=int, default=0)
    ap.add_argument("--stderr", action="append", default=[])
    ap.add_argument("--no-stderr", action="append", default=[])
    ap.add_argument("--stdout", action="append", default=[])
    ap.add_argument("--json")
    ap.add_argument("--expect", action="append", default=[])
    ap.add_argument("--exists", action="append", default=[])
    ap.add_argument("--absent", action="append", default=[])
    ap.add_argument("--rmtree", action="append", default=[])
    ap.add_argument("--tty", action="store_true")
    ap.add_argument("--cwd")
    ap.add_argument("command", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    cmd = a.command[1:] if a.command and a.command[0] == "--" else a.command
    for path in a.absent:
        if os.path.exists(path):
            os.remove(path)
    for path in a.rmtree:
        shutil.rmtree(path, ignore_errors=True)
    if a.tty:
        # script(1) gives the command a pseudo-terminal; its stdout and stderr both land in ours.
        line = " ".join(shlex.quote(c) for c in cmd)
        proc = subprocess.run(["script", "-qefc", line, "/dev/null"], cwd=a.cwd, capture_output=True, text=True,
                              stdin=subprocess.DEVNULL)
        err = proc.stdout + proc.stderr
    else:
        proc = subprocess.run(cmd, cwd=a.cwd, capture_output=True, text=True, stdin=subprocess.DEVNULL)
        err = proc.stderr
    print("$", " ".join(shlex.quote(c) for c in cmd))
    print("exit code", proc.returncode)
    print("--- stderr\n" + err.rstrip())
    failures = []
    if proc.returncode != a.rc:
        failures.append("exit code %d, expected %d" % (proc.returncode, a.rc))
    for rx in a.stderr:
        if not re.search(rx, err):
            failures.append("stderr does not match %r" % rx)
    for rx in a.stdout:
        if not re.search(rx, proc.stdout):
            failures.append("stdout does not match %r" % rx)
    for rx in a.no_stderr:
        if re.search(rx, err):
            failures.append("stderr matches %r" % rx)
    for path in a.exists:
        if not os.path.isfile(path) or os.path.getsize(path) == 0:
            failures.append("no (or an empty) file %s" % path)
    d = None
    if a.json:
        text = proc.stdout if a.json == "-" else open(a.json).read()
        try:
            d = json.loads(text)
        except ValueError as e:
            failures.append("not JSON (%s): %r" % (e, text[:300]))
    env = {"d": d, "files": lambda g: sorted(glob.glob(g)), "near": lambda x, y, t: abs(x - y) <= t,
           "os": os, "json": json,
           # a PNG's width and height, from its header
           "png_size": lambda p: struct.unpack(">II", open(p, "rb").read()[16:24])}
    for expr in a.expect:
        try:
            ok = eval(expr, env)
        except Exception as e:  # an expression that cannot even be evaluated is a failure too
            ok = False
            expr += "  (%s: %s)" % (type(e).__name__, e)
        if not ok:
            failures.append("expected: " + expr)
    if failures:
        print("--- FAILED\n" + "\n".join(failures))
        if d is not None:
            print("--- JSON\n" + json.dumps(d, indent=1)[:3000])
        return 1
    print("--- ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
