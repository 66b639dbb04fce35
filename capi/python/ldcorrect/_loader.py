"""The C library, loaded once on first use (the bindings import without it), and its version."""
from __future__ import annotations

import ctypes
import threading
from typing import Optional, Tuple

from . import _capi


_lib_lock = threading.Lock()
_lib: Optional[ctypes.CDLL] = None


def _library() -> ctypes.CDLL:
    global _lib
    if _lib is None:
        with _lib_lock:
            if _lib is None:
                _lib = _capi.load()
    return _lib


def library_path() -> str:
    """The file the C library was loaded from (LD_C_LIBRARY, LD_LIBRARY_PATH, the copy bundled in
    the package, or the system's)."""
    return getattr(_library(), "_ldcorrect_path", "")


def version_info() -> Tuple[int, int, int]:
    """The (major, minor, patch) version of the loaded library."""
    v = _library().ld_version()
    return (v // 10000, v // 100 % 100, v % 100)


def version() -> str:
    """The version of the loaded library, e.g. "0.1.0"."""
    return "%d.%d.%d" % version_info()
