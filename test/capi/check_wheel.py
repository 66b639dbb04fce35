"""The ldcorrect wheel, as a user gets it (ctest capi_python_wheel):

1. a fresh virtual environment (python -m venv; its pip reuses the system's numpy and pytest
   through --system-site-packages, so that only the build backend comes from the package index);
2. `pip wheel ./capi/python` builds a wheel (scikit-build-core runs CMake on the project) that
   holds ldcorrect and libld_c.so.<major>, and leaves nothing in the source tree;
3. `pip install` of that wheel, then `import ldcorrect` with no LD_C_LIBRARY, LD_LIBRARY_PATH or
   PYTHONPATH, from another folder: the bundled library is the one loaded;
4. the package's tests run against the installed package (LDCORRECT_TEST_INSTALLED=1).

Exit 77 (ctest's "skipped") when the machine cannot: no venv module (Debian: python3-venv) or no
package index to fetch scikit-build-core from.

    python3 check_wheel.py SOURCE_DIR WORK_DIR
"""
import glob
import os
import subprocess
import sys
import zipfile

from venv_util import fresh_venv, run

SKIP = 77


def tree_state(folder):
    """What a build could leave in the package's source folder."""
    found = set()
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            if name in ("build", "dist", "_skbuild", "__pycache__") or name.endswith((".egg-info", ".whl", ".so")):
                found.add(os.path.relpath(os.path.join(root, name), folder))
    return found


def main():
    source, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    package = os.path.join(source, "capi", "python")
    made = fresh_venv(work, ("LD_C_LIBRARY", "LD_LIBRARY_PATH"))
    if made is None:
        return SKIP
    venv, python, env = made
    env.setdefault("CMAKE_BUILD_PARALLEL_LEVEL", "1")
    before = tree_state(package)

    dist = os.path.join(work, "dist")
    r = run([python, "-m", "pip", "wheel", "--no-deps", "-w", dist, package], env=env, cwd=work)
    print(r.stdout[-4000:])
    if r.returncode != 0:
        text = r.stdout + r.stderr
        if any(s in text for s in ("No matching distribution found for scikit-build-core", "NewConnectionError",
                                   "Temporary failure in name resolution", "Network is unreachable")):
            print("SKIPPED: pip cannot fetch the build backend (scikit-build-core) from the package index:\n"
                  + r.stderr[-2000:])
            return SKIP
        print(r.stderr[-6000:])
        print("FAILED: pip wheel ./capi/python")
        return 1
    wheels = glob.glob(os.path.join(dist, "ldcorrect-*.whl"))
    if len(wheels) != 1:
        print("FAILED: expected one wheel in %s, found %s" % (dist, wheels))
        return 1
    names = zipfile.ZipFile(wheels[0]).namelist()
    print("wheel %s: %s" % (os.path.basename(wheels[0]), ", ".join(names)))
    # every module of the package (it is one module per job, re-exported by __init__.py)
    modules = sorted("ldcorrect/" + f for f in os.listdir(os.path.join(package, "ldcorrect"))
                     if f.endswith(".py"))
    for needed in modules + ["ldcorrect/py.typed"]:
        if needed not in names:
            print("FAILED: the wheel lacks %s" % needed)
            return 1
    if not any(n.startswith("ldcorrect/libld_c.so.") for n in names):
        print("FAILED: the wheel holds no ldcorrect/libld_c.so.<major>")
        return 1
    left = tree_state(package) - before
    if left:
        print("FAILED: the build left %s in %s" % (sorted(left), package))
        return 1

    r = run([python, "-m", "pip", "install", wheels[0]], env=env, cwd=work)
    if r.returncode != 0:
        print(r.stdout[-3000:] + r.stderr[-3000:])
        print("FAILED: pip install of the wheel")
        return 1
    r = run([python, "-c", "import ldcorrect, sys; print(ldcorrect.__file__); print(ldcorrect.library_path()); "
                           "print(ldcorrect.version())"], env=env, cwd=work)
    print(r.stdout + r.stderr)
    if r.returncode != 0:
        print("FAILED: import ldcorrect in a fresh virtual environment, no environment variable")
        return 1
    module, library = r.stdout.splitlines()[:2]
    if not module.startswith(venv) or not library.startswith(os.path.dirname(module)):
        print("FAILED: ldcorrect came from %s and its library from %s, not from the virtual environment %s"
              % (module, library, venv))
        return 1

    env["LDCORRECT_TEST_INSTALLED"] = "1"
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    r = subprocess.run([python, "-m", "pytest", "-p", "no:cacheprovider", "-q", "-rs",
                        os.path.join(package, "tests"), "--basetemp", os.path.join(work, "pytest")],
                       env=env, cwd=work)
    if r.returncode != 0:
        print("FAILED: the tests against the installed package")
        return 1
    print("the wheel installs, loads its own libld_c and passes the tests")
    return 0


if __name__ == "__main__":
    sys.exit(main())
