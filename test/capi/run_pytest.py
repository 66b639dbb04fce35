"""Runs the ldcorrect tests under ctest: exit 77 (ctest's "skipped") when numpy or pytest is
missing, saying how to get them, so that a machine without them reports a skip, not a pass."""
import sys

try:
    import numpy  # noqa: F401
    import pytest
except ImportError as e:
    print("SKIPPED: the Python tests need numpy and pytest (pip install numpy pytest): %s" % e)
    sys.exit(77)

sys.exit(pytest.main(["-p", "no:cacheprovider", "-q", "-rs"] + sys.argv[1:]))
